from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.repair_request_certificate import RepairRequestCertificate
from ..models.repair_request_encoding import RepairRequestEncoding
from ..models.repair_request_method import RepairRequestMethod
from ..models.repair_request_output import RepairRequestOutput
from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.binary_matrix import BinaryMatrix
  from ..models.binary_vector import BinaryVector
  from ..models.complex_vector_input import ComplexVectorInput
  from ..models.dense_matrix_input import DenseMatrixInput
  from ..models.diagonal_agents import DiagonalAgents
  from ..models.edge_ref import EdgeRef
  from ..models.matrix_agents import MatrixAgents
  from ..models.sparse_matrix_input import SparseMatrixInput





T = TypeVar("T", bound="RepairRequest")



@_attrs_define
class RepairRequest:
    """ A gain, the eigenstructure it assigned, and the edges that must disappear.

        Attributes:
            forbidden (list[EdgeRef]): Edges source → target that must disappear: F[target, source] becomes 0.
            agents (DiagonalAgents | MatrixAgents | None | Unset): The agents the gain was designed for (not with
                `design_id`).
            alpha (float | Unset): method convex: decay rate to certify. Default: 0.5.
            block_sizes (list[int] | None | Unset): Jordan block sizes of the assigned structure (default all 1).
            certificate (RepairRequestCertificate | Unset): method convex: the stability certificate (as in
                /v1/topology/design; sparse_gershgorin needs a nominal design with a root). Default:
                RepairRequestCertificate.AUTO.
            design_id (None | str | Unset): Instead of agents, gain, eigenvalues and eigenvectors: the id of a kept design
                (an answer kept with `?keep=true`, or a succeeded job's id) whose gain is repaired (its request is made again,
                docs/jobs.md).
            eigenvalues (BinaryVector | ComplexVectorInput | list[float] | None | Unset): The eigenvalues the gain assigned.
            eigenvectors (BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset): The
                eigenvectors the gain assigned (columns).
            encoding (RepairRequestEncoding | Unset): `json` (default): arrays as JSON numbers, complex ones as {re, im}.
                `base64`: arrays in the binary form {dtype, shape, base64}. Default: RepairRequestEncoding.JSON.
            formation (BinaryVector | ComplexVectorInput | list[float] | None | Unset): Formation f for the Problem 1 check;
                default the eigenvector of the eigenvalue 0.
            gain (BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset): The gain F to
                repair (m×n).
            hops (int | Unset): method convex, sparse_gershgorin: the rows that change are those losing an edge and their
                neighbourhood of this many hops. Default: 1.
            method (RepairRequestMethod | Unset): `pseudoinverse`: the paper's least-squares repair (may fail; reported).
                `convex`: a certified repair by convex optimisation (docs/theory.md §5). Default:
                RepairRequestMethod.PSEUDOINVERSE.
            output (RepairRequestOutput | Unset): Matrix form of the answer: `auto` (dense for dense designs, coo for
                structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo). Default:
                RepairRequestOutput.AUTO.
            time_limit (float | None | Unset): method convex: seconds for the solve (at most the server's
                FORMATION_CONVEX_TIME_LIMIT, its default).
            tol (float | Unset): Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge. Default: 1e-09.
     """

    forbidden: list[EdgeRef]
    agents: DiagonalAgents | MatrixAgents | None | Unset = UNSET
    alpha: float | Unset = 0.5
    block_sizes: list[int] | None | Unset = UNSET
    certificate: RepairRequestCertificate | Unset = RepairRequestCertificate.AUTO
    design_id: None | str | Unset = UNSET
    eigenvalues: BinaryVector | ComplexVectorInput | list[float] | None | Unset = UNSET
    eigenvectors: BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset = UNSET
    encoding: RepairRequestEncoding | Unset = RepairRequestEncoding.JSON
    formation: BinaryVector | ComplexVectorInput | list[float] | None | Unset = UNSET
    gain: BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset = UNSET
    hops: int | Unset = 1
    method: RepairRequestMethod | Unset = RepairRequestMethod.PSEUDOINVERSE
    output: RepairRequestOutput | Unset = RepairRequestOutput.AUTO
    time_limit: float | None | Unset = UNSET
    tol: float | Unset = 1e-09





    def to_dict(self) -> dict[str, Any]:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        forbidden = []
        for forbidden_item_data in self.forbidden:
            forbidden_item = forbidden_item_data.to_dict()
            forbidden.append(forbidden_item)



        agents: dict[str, Any] | None | Unset
        if isinstance(self.agents, Unset):
            agents = UNSET
        elif isinstance(self.agents, DiagonalAgents):
            agents = self.agents.to_dict()
        elif isinstance(self.agents, MatrixAgents):
            agents = self.agents.to_dict()
        else:
            agents = self.agents

        alpha = self.alpha

        block_sizes: list[int] | None | Unset
        if isinstance(self.block_sizes, Unset):
            block_sizes = UNSET
        elif isinstance(self.block_sizes, list):
            block_sizes = self.block_sizes


        else:
            block_sizes = self.block_sizes

        certificate: str | Unset = UNSET
        if not isinstance(self.certificate, Unset):
            certificate = self.certificate.value


        design_id: None | str | Unset
        if isinstance(self.design_id, Unset):
            design_id = UNSET
        else:
            design_id = self.design_id

        eigenvalues: dict[str, Any] | list[float] | None | Unset
        if isinstance(self.eigenvalues, Unset):
            eigenvalues = UNSET
        elif isinstance(self.eigenvalues, list):
            eigenvalues = self.eigenvalues


        elif isinstance(self.eigenvalues, ComplexVectorInput):
            eigenvalues = self.eigenvalues.to_dict()
        elif isinstance(self.eigenvalues, BinaryVector):
            eigenvalues = self.eigenvalues.to_dict()
        else:
            eigenvalues = self.eigenvalues

        eigenvectors: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.eigenvectors, Unset):
            eigenvectors = UNSET
        elif isinstance(self.eigenvectors, list):
            eigenvectors = []
            for componentsschemas_matrix_input_type_0_item_data in self.eigenvectors:
                componentsschemas_matrix_input_type_0_item = componentsschemas_matrix_input_type_0_item_data


                eigenvectors.append(componentsschemas_matrix_input_type_0_item)


        elif isinstance(self.eigenvectors, DenseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, SparseMatrixInput):
            eigenvectors = self.eigenvectors.to_dict()
        elif isinstance(self.eigenvectors, BinaryMatrix):
            eigenvectors = self.eigenvectors.to_dict()
        else:
            eigenvectors = self.eigenvectors

        encoding: str | Unset = UNSET
        if not isinstance(self.encoding, Unset):
            encoding = self.encoding.value


        formation: dict[str, Any] | list[float] | None | Unset
        if isinstance(self.formation, Unset):
            formation = UNSET
        elif isinstance(self.formation, list):
            formation = self.formation


        elif isinstance(self.formation, ComplexVectorInput):
            formation = self.formation.to_dict()
        elif isinstance(self.formation, BinaryVector):
            formation = self.formation.to_dict()
        else:
            formation = self.formation

        gain: dict[str, Any] | list[list[float]] | None | Unset
        if isinstance(self.gain, Unset):
            gain = UNSET
        elif isinstance(self.gain, list):
            gain = []
            for componentsschemas_matrix_input_type_0_item_data in self.gain:
                componentsschemas_matrix_input_type_0_item = componentsschemas_matrix_input_type_0_item_data


                gain.append(componentsschemas_matrix_input_type_0_item)


        elif isinstance(self.gain, DenseMatrixInput):
            gain = self.gain.to_dict()
        elif isinstance(self.gain, SparseMatrixInput):
            gain = self.gain.to_dict()
        elif isinstance(self.gain, BinaryMatrix):
            gain = self.gain.to_dict()
        else:
            gain = self.gain

        hops = self.hops

        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method.value


        output: str | Unset = UNSET
        if not isinstance(self.output, Unset):
            output = self.output.value


        time_limit: float | None | Unset
        if isinstance(self.time_limit, Unset):
            time_limit = UNSET
        else:
            time_limit = self.time_limit

        tol = self.tol


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "forbidden": forbidden,
        })
        if agents is not UNSET:
            field_dict["agents"] = agents
        if alpha is not UNSET:
            field_dict["alpha"] = alpha
        if block_sizes is not UNSET:
            field_dict["block_sizes"] = block_sizes
        if certificate is not UNSET:
            field_dict["certificate"] = certificate
        if design_id is not UNSET:
            field_dict["design_id"] = design_id
        if eigenvalues is not UNSET:
            field_dict["eigenvalues"] = eigenvalues
        if eigenvectors is not UNSET:
            field_dict["eigenvectors"] = eigenvectors
        if encoding is not UNSET:
            field_dict["encoding"] = encoding
        if formation is not UNSET:
            field_dict["formation"] = formation
        if gain is not UNSET:
            field_dict["gain"] = gain
        if hops is not UNSET:
            field_dict["hops"] = hops
        if method is not UNSET:
            field_dict["method"] = method
        if output is not UNSET:
            field_dict["output"] = output
        if time_limit is not UNSET:
            field_dict["time_limit"] = time_limit
        if tol is not UNSET:
            field_dict["tol"] = tol

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.binary_matrix import BinaryMatrix # noqa: PLC0415
        from ..models.binary_vector import BinaryVector # noqa: PLC0415
        from ..models.complex_vector_input import ComplexVectorInput # noqa: PLC0415
        from ..models.dense_matrix_input import DenseMatrixInput # noqa: PLC0415
        from ..models.diagonal_agents import DiagonalAgents # noqa: PLC0415
        from ..models.edge_ref import EdgeRef # noqa: PLC0415
        from ..models.matrix_agents import MatrixAgents # noqa: PLC0415
        from ..models.sparse_matrix_input import SparseMatrixInput # noqa: PLC0415
        d = dict(src_dict)
        forbidden = []
        _forbidden = d.pop("forbidden")
        for forbidden_item_data in (_forbidden):
            forbidden_item = EdgeRef.from_dict(forbidden_item_data)



            forbidden.append(forbidden_item)


        def _parse_agents(data: object) -> DiagonalAgents | MatrixAgents | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_agents_input_type_0 = DiagonalAgents.from_dict(data)



                return componentsschemas_agents_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_agents_input_type_1 = MatrixAgents.from_dict(data)



                return componentsschemas_agents_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(DiagonalAgents | MatrixAgents | None | Unset, data)

        agents = _parse_agents(d.pop("agents", UNSET))


        alpha = d.pop("alpha", UNSET)

        def _parse_block_sizes(data: object) -> list[int] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                block_sizes_type_0 = cast(list[int], data)

                return block_sizes_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[int] | None | Unset, data)

        block_sizes = _parse_block_sizes(d.pop("block_sizes", UNSET))


        _certificate = d.pop("certificate", UNSET)
        certificate: RepairRequestCertificate | Unset
        if isinstance(_certificate,  Unset):
            certificate = UNSET
        else:
            certificate = RepairRequestCertificate(_certificate)




        def _parse_design_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        design_id = _parse_design_id(d.pop("design_id", UNSET))


        def _parse_eigenvalues(data: object) -> BinaryVector | ComplexVectorInput | list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = cast(list[float], data)

                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = ComplexVectorInput.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_2 = BinaryVector.from_dict(data)



                return componentsschemas_vector_input_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryVector | ComplexVectorInput | list[float] | None | Unset, data)

        eigenvalues = _parse_eigenvalues(d.pop("eigenvalues", UNSET))


        def _parse_eigenvectors(data: object) -> BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_matrix_input_type_0 = []
                _componentsschemas_matrix_input_type_0 = data
                for componentsschemas_matrix_input_type_0_item_data in (_componentsschemas_matrix_input_type_0):
                    componentsschemas_matrix_input_type_0_item = cast(list[float], componentsschemas_matrix_input_type_0_item_data)

                    componentsschemas_matrix_input_type_0.append(componentsschemas_matrix_input_type_0_item)

                return componentsschemas_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_0 = DenseMatrixInput.from_dict(data)



                return componentsschemas_matrix_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_1 = SparseMatrixInput.from_dict(data)



                return componentsschemas_matrix_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_2 = BinaryMatrix.from_dict(data)



                return componentsschemas_matrix_object_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset, data)

        eigenvectors = _parse_eigenvectors(d.pop("eigenvectors", UNSET))


        _encoding = d.pop("encoding", UNSET)
        encoding: RepairRequestEncoding | Unset
        if isinstance(_encoding,  Unset):
            encoding = UNSET
        else:
            encoding = RepairRequestEncoding(_encoding)




        def _parse_formation(data: object) -> BinaryVector | ComplexVectorInput | list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_vector_input_type_0 = cast(list[float], data)

                return componentsschemas_vector_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_1 = ComplexVectorInput.from_dict(data)



                return componentsschemas_vector_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_vector_input_type_2 = BinaryVector.from_dict(data)



                return componentsschemas_vector_input_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryVector | ComplexVectorInput | list[float] | None | Unset, data)

        formation = _parse_formation(d.pop("formation", UNSET))


        def _parse_gain(data: object) -> BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                componentsschemas_matrix_input_type_0 = []
                _componentsschemas_matrix_input_type_0 = data
                for componentsschemas_matrix_input_type_0_item_data in (_componentsschemas_matrix_input_type_0):
                    componentsschemas_matrix_input_type_0_item = cast(list[float], componentsschemas_matrix_input_type_0_item_data)

                    componentsschemas_matrix_input_type_0.append(componentsschemas_matrix_input_type_0_item)

                return componentsschemas_matrix_input_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_0 = DenseMatrixInput.from_dict(data)



                return componentsschemas_matrix_object_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_1 = SparseMatrixInput.from_dict(data)



                return componentsschemas_matrix_object_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_matrix_object_type_2 = BinaryMatrix.from_dict(data)



                return componentsschemas_matrix_object_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BinaryMatrix | DenseMatrixInput | list[list[float]] | None | SparseMatrixInput | Unset, data)

        gain = _parse_gain(d.pop("gain", UNSET))


        hops = d.pop("hops", UNSET)

        _method = d.pop("method", UNSET)
        method: RepairRequestMethod | Unset
        if isinstance(_method,  Unset):
            method = UNSET
        else:
            method = RepairRequestMethod(_method)




        _output = d.pop("output", UNSET)
        output: RepairRequestOutput | Unset
        if isinstance(_output,  Unset):
            output = UNSET
        else:
            output = RepairRequestOutput(_output)




        def _parse_time_limit(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        time_limit = _parse_time_limit(d.pop("time_limit", UNSET))


        tol = d.pop("tol", UNSET)

        repair_request = cls(
            forbidden=forbidden,
            agents=agents,
            alpha=alpha,
            block_sizes=block_sizes,
            certificate=certificate,
            design_id=design_id,
            eigenvalues=eigenvalues,
            eigenvectors=eigenvectors,
            encoding=encoding,
            formation=formation,
            gain=gain,
            hops=hops,
            method=method,
            output=output,
            time_limit=time_limit,
            tol=tol,
        )

        return repair_request

