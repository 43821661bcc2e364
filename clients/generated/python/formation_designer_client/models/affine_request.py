from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.affine_request_encoding import AffineRequestEncoding
from ..models.affine_request_output import AffineRequestOutput
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.affine_pose import AffinePose
  from ..models.affine_simulate import AffineSimulate
  from ..models.binary_vector import BinaryVector
  from ..models.diagonal_agents import DiagonalAgents
  from ..models.edge_ref import EdgeRef
  from ..models.real_binary_matrix import RealBinaryMatrix
  from ..models.real_dense_matrix import RealDenseMatrix





T = TypeVar("T", bound="AffineRequest")



@_attrs_define
class AffineRequest:
    """ A formation of real points in 2-D or 3-D: d + 1 leaders, barycentric anchors.

        Attributes:
            positions (list[list[float]] | RealBinaryMatrix | RealDenseMatrix): A real matrix: rows of numbers, or an object
                tagged by `format` (dense, binary).
            agents (DiagonalAgents | None | Unset): First-order agents per axis ẋᵢ = aᵢ xᵢ + bᵢ uᵢ (real); default a = 0, b
                = 1.
            allowed_links (list[EdgeRef] | None | Unset): Anchors only among these links (target may listen to source).
            anchors (list[list[int]] | None | Unset): Given anchors: N rows of d + 1 agents, rows of −1 for the d + 1
                leaders.
            eigenvalues (BinaryVector | list[float] | None | Unset): One real eigenvalue per agent (negative at followers;
                leaders' ignored).
            encoding (AffineRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re, im}.
                `base64`: arrays in the binary form {dtype, shape, base64}. Default: AffineRequestEncoding.JSON.
            initial_positions (list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset): X(0) (N × d): predict
                the limit, and simulate with `simulate`.
            leader_gain (float | Unset): kₗ of the pinned leaders' ẋₗ = −kₗ (xₗ − Tₗ). Default: 1.0.
            leaders (list[int] | None | Unset): d + 1 affinely independent leaders (0-based); default chosen.
            margin (float | Unset): Default follower eigenvalue −margin. Default: 1.0.
            output (AffineRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo for
                structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                AffineRequestOutput.AUTO.
            pose (AffinePose | None | Unset): Pin the leaders at a similar copy of their points (instead of targets).
            simulate (AffineSimulate | None | Unset): Also return exact trajectories from `initial_positions`.
            targets (list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset): Pin the leaders: (d + 1) × d
                targets, in the order of `leaders` (or of the chosen leaders in the answer). Omitted with `pose`: free leaders.
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    positions: list[list[float]] | RealBinaryMatrix | RealDenseMatrix
    agents: DiagonalAgents | None | Unset = UNSET
    allowed_links: list[EdgeRef] | None | Unset = UNSET
    anchors: list[list[int]] | None | Unset = UNSET
    eigenvalues: BinaryVector | list[float] | None | Unset = UNSET
    encoding: AffineRequestEncoding | Unset = AffineRequestEncoding.JSON
    initial_positions: list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset = UNSET
    leader_gain: float | Unset = 1.0
    leaders: list[int] | None | Unset = UNSET
    margin: float | Unset = 1.0
    output: AffineRequestOutput | Unset = AffineRequestOutput.AUTO
    pose: AffinePose | None | Unset = UNSET
    simulate: AffineSimulate | None | Unset = UNSET
    targets: list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset = UNSET
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.affine_pose import AffinePose # noqa: PLC0415
        from ..models.affine_simulate import AffineSimulate # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.real_binary_matrix import RealBinaryMatrix # noqa: PLC0415
        from ..models.real_dense_matrix import RealDenseMatrix # noqa: PLC0415
        positions: dict[str, Any] | list[list[float]]
        if isinstance(self.positions, list):
            positions = []
            for componentsschemas_real_matrix_input_type_0_item_data in self.positions:
                componentsschemas_real_matrix_input_type_0_item = componentsschemas_real_matrix_input_type_0_item_data


                positions.append(componentsschemas_real_matrix_input_type_0_item)


        elif isinstance(self.positions, RealDenseMatrix):
            positions = self.positions.to_dict()
        else:
            positions = self.positions.to_dict()


        agents: dict[str, Any] | None | Unset
        if isinstance(self.agents, Unset):
            agents = UNSET
        elif isinstance(self.agents, DiagonalAgents):
            agents = self.agents.to_dict()
        else:
            agents = self.agents

        allowed_links: list[dict[str, Any]] | None | Unset
        if isinstance(self.allowed_links, Unset):
            allowed_links = UNSET
        elif isinstance(self.allowed_links, list):
            allowed_links = []
            for allowed_links_type_0_item_data in self.allowed_links:
                allowed_links_type_0_item = allowed_links_type_0_item_data.to_dict()
                allowed_links.append(allowed_links_type_0_item)


        else:
            allowed_links = self.allowed_links

        anchors: list[list[int]] | None | Unset
        if isinstance(self.anchors, Unset):
            anchors = UNSET
        elif isinstance(self.anchors, list):
            anchors = []
            for anchors_type_0_item_data in self.anchors:
                anchors_type_0_item = anchors_type_0_item_data


                anchors.append(anchors_type_0_item)


        else:
            anchors = self.anchors

        eigenvalues: dict[str, Any] | list[float] | None | Unset
        if isinstance(self.eigenvalues, Unset):
            eigenvalues = UNSET
        elif isinstance(self.eigenvalues, list):
            eigenvalues = self.eigenvalues


        elif isinstance(self.eigenvalues, BinaryVector):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues

        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        initial_positions: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.initial_positions, Unset):
            initial_positions = UNSET
        elif isinstance(self.initial_positions, list):
            initial_positions = []
            for componentsschemas_real_matrix_input_type_0_item_data in self.initial_positions:
                componentsschemas_real_matrix_input_type_0_item = componentsschemas_real_matrix_input_type_0_item_data


                initial_positions.append(componentsschemas_real_matrix_input_type_0_item)


        elif isinstance(self.initial_positions, RealDenseMatrix):
            initial_positions = self.initial_positions.to_dict()
        elif isinstance(self.initial_positions, RealBinaryMatrix):
            initial_positions = self.initial_positions.to_dict()
        else:
            initial_positions = self.initial_positions

        leader_gain = self.leader_gain

        leaders: list[int] | None | Unset
        if isinstance(self.leaders, Unset):
            leaders = UNSET
        elif isinstance(self.leaders, list):
            leaders = self.leaders


        else:
            leaders = self.leaders

        margin = self.margin

        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value


        pose: dict[str, Any] | None | Unset
        if isinstance(self.pose, Unset):
            pose = UNSET
        elif isinstance(self.pose, AffinePose):
            pose = self.pose.to_dict()
        else:
            pose = self.pose

        simulate: dict[str, Any] | None | Unset
        if isinstance(self.simulate, Unset):
            simulate = UNSET
        elif isinstance(self.simulate, AffineSimulate):
            simulate = self.simulate.to_dict()
        else:
            simulate = self.simulate

        targets: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.targets, Unset):
            targets = UNSET
        elif isinstance(self.targets, list):
            targets = []
            for componentsschemas_real_matrix_input_type_0_item_data in self.targets:
                componentsschemas_real_matrix_input_type_0_item = componentsschemas_real_matrix_input_type_0_item_data


                targets.append(componentsschemas_real_matrix_input_type_0_item)


        elif isinstance(self.targets, RealDenseMatrix):
            targets = self.targets.to_dict()
        elif isinstance(self.targets, RealBinaryMatrix):
            targets = self.targets.to_dict()
        else:
            targets = self.targets

        tol = self.tol


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "positions": positions,
        })
        if agents is not UNSET:
            field_dict["agents"] = agents
        if allowed_links is not UNSET:
            field_dict["allowed_links"] = allowed_links
        if anchors is not UNSET:
            field_dict["anchors"] = anchors
        if eigenvalues is not UNSET:
            field_dict["eigenvalues"] = eigenvalues
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if initial_positions is not UNSET:
            field_dict["initial_positions"] = initial_positions
        if leader_gain is not UNSET:
            field_dict["leader_gain"] = leader_gain
        if leaders is not UNSET:
            field_dict["leaders"] = leaders
        if margin is not UNSET:
            field_dict["margin"] = margin
        if output is not UNSET:
            field_dict["output"] = output
        if pose is not UNSET:
            field_dict["pose"] = pose
        if simulate is not UNSET:
            field_dict["simulate"] = simulate
        if targets is not UNSET:
            field_dict["targets"] = targets
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.affine_pose import AffinePose # noqa: PLC0415
        from ..models.affine_simulate import AffineSimulate # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.real_binary_matrix import RealBinaryMatrix # noqa: PLC0415
        from ..models.real_dense_matrix import RealDenseMatrix # noqa: PLC0415
        d = dict(src_dict)
        def _parse_positions(data: object) -> list[list[float]] | RealBinaryMatrix | RealDenseMatrix:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_matrix_input_type_0 = []
                _componentsschemas_real_matrix_input_type_0 = data
                for componentsschemas_real_matrix_input_type_0_item_data in (_componentsschemas_real_matrix_input_type_0):
                    componentsschemas_real_matrix_input_type_0_item = cast(list[float], componentsschemas_real_matrix_input_type_0_item_data)

                    componentsschemas_real_matrix_input_type_0.append(componentsschemas_real_matrix_input_type_0_item)

                return componentsschemas_real_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_object_type_0 = RealDenseMatrix.from_dict(data)



                return componentsschemas_real_matrix_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_real_matrix_object_type_1 = RealBinaryMatrix.from_dict(data)



            return componentsschemas_real_matrix_object_type_1

        positions = _parse_positions(d.pop("positions"))


        def _parse_agents(data: object) -> DiagonalAgents | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                agents_type_0 = DiagonalAgents.from_dict(data)



                return agents_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(DiagonalAgents | None | Unset, data)

        agents = _parse_agents(d.pop("agents", UNSET))


        def _parse_allowed_links(data: object) -> list[EdgeRef] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                allowed_links_type_0 = []
                _allowed_links_type_0 = data
                for allowed_links_type_0_item_data in (_allowed_links_type_0):
                    allowed_links_type_0_item = EdgeRef.from_dict(allowed_links_type_0_item_data)



                    allowed_links_type_0.append(allowed_links_type_0_item)

                return allowed_links_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[EdgeRef] | None | Unset, data)

        allowed_links = _parse_allowed_links(d.pop("allowed_links", UNSET))


        def _parse_anchors(data: object) -> list[list[int]] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                anchors_type_0 = []
                _anchors_type_0 = data
                for anchors_type_0_item_data in (_anchors_type_0):
                    anchors_type_0_item = cast(list[int], anchors_type_0_item_data)

                    anchors_type_0.append(anchors_type_0_item)

                return anchors_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[list[int]] | None | Unset, data)

        anchors = _parse_anchors(d.pop("anchors", UNSET))


        def _parse_eigenvalues(data: object) -> BinaryVector | list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_vector_input_type_0 = cast(list[float], data)

                return componentsschemas_real_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_vector_input_type_1 = BinaryVector.from_dict(data)



                return componentsschemas_real_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryVector | list[float] | None | Unset, data)

        eigenvalues = _parse_eigenvalues(d.pop("eigenvalues", UNSET))


        _encoding = d.pop("encoding", UNSET)
        encoding: AffineRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = AffineRequestEncoding(_encoding)




        def _parse_initial_positions(data: object) -> list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_matrix_input_type_0 = []
                _componentsschemas_real_matrix_input_type_0 = data
                for componentsschemas_real_matrix_input_type_0_item_data in (_componentsschemas_real_matrix_input_type_0):
                    componentsschemas_real_matrix_input_type_0_item = cast(list[float], componentsschemas_real_matrix_input_type_0_item_data)

                    componentsschemas_real_matrix_input_type_0.append(componentsschemas_real_matrix_input_type_0_item)

                return componentsschemas_real_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_object_type_0 = RealDenseMatrix.from_dict(data)



                return componentsschemas_real_matrix_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_object_type_1 = RealBinaryMatrix.from_dict(data)



                return componentsschemas_real_matrix_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset, data)

        initial_positions = _parse_initial_positions(d.pop("initial_positions", UNSET))


        leader_gain = d.pop("leader_gain", UNSET)

        def _parse_leaders(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                leaders_type_0 = cast(list[int], data)

                return leaders_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        leaders = _parse_leaders(d.pop("leaders", UNSET))


        margin = d.pop("margin", UNSET)

        _output = d.pop("output", UNSET)
        output: AffineRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = AffineRequestOutput(_output)




        def _parse_pose(data: object) -> AffinePose | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                pose_type_0 = AffinePose.from_dict(data)



                return pose_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AffinePose | None | Unset, data)

        pose = _parse_pose(d.pop("pose", UNSET))


        def _parse_simulate(data: object) -> AffineSimulate | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                simulate_type_0 = AffineSimulate.from_dict(data)



                return simulate_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(AffineSimulate | None | Unset, data)

        simulate = _parse_simulate(d.pop("simulate", UNSET))


        def _parse_targets(data: object) -> list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_real_matrix_input_type_0 = []
                _componentsschemas_real_matrix_input_type_0 = data
                for componentsschemas_real_matrix_input_type_0_item_data in (_componentsschemas_real_matrix_input_type_0):
                    componentsschemas_real_matrix_input_type_0_item = cast(list[float], componentsschemas_real_matrix_input_type_0_item_data)

                    componentsschemas_real_matrix_input_type_0.append(componentsschemas_real_matrix_input_type_0_item)

                return componentsschemas_real_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_object_type_0 = RealDenseMatrix.from_dict(data)



                return componentsschemas_real_matrix_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_real_matrix_object_type_1 = RealBinaryMatrix.from_dict(data)



                return componentsschemas_real_matrix_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[list[float]] | None | RealBinaryMatrix | RealDenseMatrix | Unset, data)

        targets = _parse_targets(d.pop("targets", UNSET))


        tol = d.pop("tol", UNSET)

        affine_request = cls(
            positions=positions,
            agents=agents,
            allowed_links=allowed_links,
            anchors=anchors,
            eigenvalues=eigenvalues,
            encoding=encoding,
            initial_positions=initial_positions,
            leader_gain=leader_gain,
            leaders=leaders,
            margin=margin,
            output=output,
            pose=pose,
            simulate=simulate,
            targets=targets,
            tol=tol,
        )

        return affine_request

