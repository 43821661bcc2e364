"""Wire building blocks shared by every resource: arrays, matrices, graphs, verification.

Input fields use annotated numpy types (``Vector``, ``Matrix``, …) whose
validator is :mod:`service.wire` — one numpy conversion per field, no Python
object per element after parsing — while their documented schema is the
named union of wire forms (``VectorInput``, ``MatrixInput``).  Response
models are separate classes (``*Out``) describing what the service writes.
"""

from __future__ import annotations

import functools
from types import UnionType
from typing import Annotated, Any, Literal, Union, get_args, get_origin

import numpy as np
import scipy.sparse as sp
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    PlainValidator,
    RootModel,
    Tag,
    ValidationInfo,
    model_validator,
)

from .. import wire
from ..settings import Settings
from .forms import (
    BinaryArray,
    BinaryMatrix,
    BinaryVector,
    ComplexNumber,
    ComplexNumberInput,
    ComplexVector,
    ComplexVectorInput,
    DenseMatrix,
    DenseMatrixInput,
    IndexArray,
    IndexArrayInput,
    MatrixInput,
    MatrixObject,
    Number,
    Numbers,
    RealArray,
    RealArrayInput,
    RealBinaryMatrix,
    RealDenseMatrix,
    RealMatrixInput,
    RealMatrixObject,
    RealVectorInput,
    Rows,
    ScalarInput,
    SparseMatrix,
    SparseMatrixInput,
    VectorInput,
    discriminated,
    one_of,
    tag_required,
)

__all__ = [
    "RequestModel",
    "ResponseModel",
    "BinaryArray",
    "ComplexNumber",
    "ComplexVector",
    "ComplexNumberInput",
    "ComplexVectorInput",
    "DenseMatrixInput",
    "RealDenseMatrix",
    "BinaryMatrix",
    "BinaryVector",
    "IndexArrayInput",
    "RealBinaryMatrix",
    "MatrixObject",
    "RealMatrixObject",
    "RealMatrixInput",
    "Number",
    "Numbers",
    "Rows",
    "one_of",
    "discriminated",
    "tag_required",
    "DenseMatrix",
    "SparseMatrix",
    "SparseMatrixInput",
    "IndexArray",
    "RealArray",
    "RealArrayInput",
    "VectorInput",
    "RealVectorInput",
    "MatrixInput",
    "ScalarInput",
    "Vector",
    "RealVector",
    "Matrix",
    "SparseOrDenseMatrix",
    "Scalar",
    "IntList",
    "IntLists",
    "BlockSizes",
    "Groups",
    "VectorOut",
    "RealVectorOut",
    "MatrixOut",
    "EdgeOut",
    "CommunicationEdge",
    "GraphOut",
    "VerificationOut",
    "EncodingField",
    "OutputField",
    "TolField",
    "DiagonalAgents",
    "MatrixAgents",
    "AgentsInput",
    "agents_tag",
    "agents_schema",
    "agents_discriminator",
    "EdgeRef",
    "EdgePairOut",
    "SolverStatsOut",
    "DesignVerificationOut",
    "SimulateOptions",
    "TrajectoryOut",
    "SvgOut",
    "RenderField",
    "SimulateField",
    "RigidSimulateOptions",
    "RigidSimulateField",
]


class RequestModel(BaseModel):
    """Base of request models: unknown keys are errors (they are usually typos)."""

    # strict: no "1" for 1, 1.5 for an integer or 0 for false (what the document says is
    # wrong); JSON Schema's integers include 2.0, so integer fields take it as 2
    model_config = ConfigDict(extra="forbid", arbitrary_types_allowed=True, strict=True)

    @model_validator(mode="before")
    @classmethod
    def _integral_numbers(cls, data: Any) -> Any:
        if isinstance(data, dict):
            names = _integer_fields(cls)
            for k in names:  # a model has few integer fields (often none)
                if isinstance(data.get(k), float):
                    return {k: wire.integral(v) if k in names else v for k, v in data.items()}
        return data


@functools.cache
def _integer_fields(model: type[BaseModel]) -> frozenset[str]:
    """The fields of ``model`` whose type is an integer (or an optional one)."""
    return frozenset(
        name
        for name, field in model.model_fields.items()
        if field.annotation is int or (
            get_origin(field.annotation) in (Union, UnionType)
            and int in get_args(field.annotation)
        )
    )


class ResponseModel(BaseModel):
    """Base of response models (documentation and client generation)."""

    model_config = ConfigDict(extra="forbid")


# --------------------------------------------------------------------------- validators


def _name(info: ValidationInfo) -> str:
    return info.field_name or "value"


def _limit(info: ValidationInfo, field: str) -> int:
    """An agent limit of the settings in the validation context (their defaults without one)."""
    settings = (info.context or {}).get("settings")
    if settings is None:
        return int(Settings.model_fields[field].default)
    return int(getattr(settings, field))


def _vector(value: Any, info: ValidationInfo) -> np.ndarray:
    return wire.decode_array(value, _name(info), ndim=1)


def _real_vector(value: Any, info: ValidationInfo) -> np.ndarray:
    return wire.decode_real(value, _name(info), ndim=1)


def _dense_matrix(value: Any, info: ValidationInfo) -> np.ndarray:
    # a coo shape is checked against the dense limit before anything is allocated
    matrix = wire.decode_matrix(
        value, _name(info), max_size=_limit(info, "max_dense_agents"), limit="dense"
    )
    return matrix.toarray() if sp.issparse(matrix) else matrix


def _any_matrix(value: Any, info: ValidationInfo) -> np.ndarray | sp.csr_array:
    return wire.decode_matrix(
        value, _name(info), max_size=_limit(info, "max_structured_agents"), limit="structured"
    )


def _scalar(value: Any, info: ValidationInfo) -> complex | float:
    arr = wire.decode_array(value, _name(info), ndim=0)
    return complex(arr) if np.iscomplexobj(arr) else float(arr)


def _tolist(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, list):  # 2.0 is the integer 2 (JSON Schema), at any depth
        return [_tolist(v) if isinstance(v, list | np.ndarray) else wire.integral(v) for v in value]
    return value


#: a real or complex 1-D array (any wire form)
Vector = Annotated[np.ndarray, PlainValidator(_vector, json_schema_input_type=VectorInput)]
#: a real 1-D array
RealVector = Annotated[
    np.ndarray, PlainValidator(_real_vector, json_schema_input_type=RealVectorInput)
]
#: a dense real or complex matrix (coo accepted up to the dense agent limit)
Matrix = Annotated[np.ndarray, PlainValidator(_dense_matrix, json_schema_input_type=MatrixInput)]
#: a matrix kept sparse when it is sent as coo
SparseOrDenseMatrix = Annotated[
    Any, PlainValidator(_any_matrix, json_schema_input_type=MatrixInput)
]
#: a real or complex number
Scalar = Annotated[Any, PlainValidator(_scalar, json_schema_input_type=ScalarInput)]
#: a list of integers (long ones may arrive pre-decoded as arrays)
IntList = Annotated[list[int], BeforeValidator(_tolist)]
#: a list of lists of integers (rectangular ones may arrive as one 2-D array)
IntLists = Annotated[list[IntList], BeforeValidator(_tolist)]
#: groups of agent indices: at least one group, none empty
Groups = Annotated[
    list[Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=1)]],
    BeforeValidator(_tolist),
    Field(min_length=1),
]
#: Jordan block sizes: at least one, each at least 1
BlockSizes = Annotated[
    list[Annotated[int, Field(ge=1)]], BeforeValidator(_tolist), Field(min_length=1)
]

EncodingField = Annotated[
    wire.Encoding,
    Field(
        description="`json` (default): arrays as JSON numbers, complex ones as {re, im}. "
        "`base64`: arrays in the binary form {dtype, shape, base64}."
    ),
]
OutputField = Annotated[
    wire.Output,
    Field(
        description="Matrix form of the answer: `auto` (dense for dense designs, coo for "
        "structured ones), `dense` (refused above the dense agent limit) or `sparse` (coo)."
    ),
]
TolField = Annotated[
    float,
    Field(
        gt=0,
        lt=1,
        description="Relative zero tolerance: |M[i,j]| ≤ tol·max(1, max|M|) counts as no edge.",
    ),
]


def _examples_and_tag(example: dict[str, Any], field: str = "kind") -> Any:
    """``json_schema_extra``: an example, and the tag ``field`` required (:func:`tag_required`)."""
    required = tag_required(field)

    def extra(schema: dict[str, Any]) -> None:
        required(schema)
        schema["examples"] = [example]

    return extra


class DiagonalAgents(RequestModel):
    """Uncoupled agents ``ẋᵢ = aᵢ xᵢ + bᵢ uᵢ`` (A and B diagonal), ``kind: diagonal``."""

    model_config = ConfigDict(
        json_schema_extra=_examples_and_tag(
            {
                "kind": "diagonal",
                "a": [1.6, 4.7, 3.0, -0.7, -4.2],
                "b": [0.2, 1.5, -0.5, -3.3, -3.7],
            }
        )
    )

    kind: Literal["diagonal"] = Field(
        "diagonal", description="Always `diagonal` (may be left out: {a, b} says it)."
    )
    a: Vector = Field(description="Diagonal of A: each agent's own drift.")
    b: Vector = Field(description="Diagonal of B: each agent's input gain (nonzero).")

    @model_validator(mode="after")
    def _one_of_each_per_agent(self) -> DiagonalAgents:
        if self.a.size != self.b.size:
            raise ValueError(
                f"a has {self.a.size} entries and b {self.b.size}: give one of each per agent."
            )
        return self

    @property
    def n(self) -> int:
        """The number of agents."""
        return int(self.a.size)


class MatrixAgents(RequestModel):
    """Agents with general dynamics ``ẋ = A x + B u``, ``kind: matrix``."""

    model_config = ConfigDict(
        json_schema_extra=_examples_and_tag(
            {
                "kind": "matrix",
                "A": [[0, 0.5, 0, 0], [0, 0, 0, 0], [-0.5, 0, 0, 0], [0, 0, 2, 0]],
                "B": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
            }
        )
    )

    kind: Literal["matrix"] = Field(
        "matrix", description="Always `matrix` (may be left out: {A, B} says it)."
    )
    A: Matrix = Field(description="State matrix, n×n (physical coupling between agents).")
    B: Matrix = Field(description="Input matrix, n×m with m ≤ n and independent columns.")

    @property
    def n(self) -> int:
        """The number of agents."""
        return int(self.A.shape[0])


def agents_tag(value: Any) -> str | None:
    """The member of an agents union a body is: its ``kind``, else read off its keys.

    Bodies of earlier versions have no ``kind``: ``{A, B}`` is ``matrix``,
    ``{models, …}`` is ``team`` and anything else ``diagonal`` (whose model
    then names what is missing).
    """
    if not isinstance(value, dict):
        return "diagonal"  # refused there, with the diagonal form's message
    kind = value.get("kind")
    if kind is not None:
        return kind if isinstance(kind, str) else None
    if "A" in value or "B" in value:
        return "matrix"
    if "models" in value:
        return "team"
    return "diagonal"


#: the discriminator of the agents unions in the document
AGENT_MODELS = {"diagonal": "DiagonalAgents", "matrix": "MatrixAgents", "team": "TeamAgents"}


def agents_discriminator(*kinds: str) -> Discriminator:
    """The agents union's discriminator: :func:`agents_tag`, refusing other kinds by name."""
    return Discriminator(
        agents_tag,
        custom_error_type="agents_kind",
        custom_error_message="agents: kind must be "
        + " or ".join(repr(k) for k in kinds)
        + " (or left out, when the keys say it)",
    )


def agents_schema(*kinds: str) -> Any:
    """``json_schema_extra`` of an agents union of ``kinds`` (:data:`AGENT_MODELS`)."""
    return discriminated("kind", {k: AGENT_MODELS[k] for k in kinds})


class AgentsInput(
    RootModel[
        Annotated[
            Annotated[DiagonalAgents, Tag("diagonal")] | Annotated[MatrixAgents, Tag("matrix")],
            agents_discriminator("diagonal", "matrix"),
        ]
    ]
):
    """The agents: ``{kind: diagonal, a, b}`` or ``{kind: matrix, A, B}`` (full matrices)."""

    model_config = ConfigDict(json_schema_extra=agents_schema("diagonal", "matrix"))

    @property
    def n(self) -> int:
        """The number of agents."""
        return self.root.n


# --------------------------------------------------------------------------- responses


class VectorOut(RootModel[ComplexVector | BinaryArray]):
    """A complex vector: {re, im} (real or not), or complex128 binary when asked."""

    model_config = ConfigDict(json_schema_extra=one_of)


class RealVectorOut(RootModel[list[float] | BinaryArray]):
    """A real vector: a JSON list, or float64 binary when asked."""

    model_config = ConfigDict(json_schema_extra=one_of)


class MatrixOut(RootModel[DenseMatrix | SparseMatrix | BinaryMatrix]):
    """A complex matrix: {format: dense}, {format: coo} or {format: binary} (complex128)."""

    model_config = ConfigDict(json_schema_extra=one_of)


class EdgeOut(ResponseModel):
    """Edge ``source → target``: agent ``target`` uses agent ``source``'s state."""

    source: int = Field(description="0-based agent whose state is used (column j of M).")
    target: int = Field(description="0-based agent that uses it (row i of M).")
    weight: ComplexNumber = Field(description="The closed-loop entry M[target, source].")


class CommunicationEdge(ResponseModel):
    """Input ``target`` reads state ``source``: ``F[target, source] ≠ 0``."""

    source: int = Field(description="0-based agent whose state is read.")
    target: int = Field(description="0-based input (agent) that reads it.")


class GraphOut(ResponseModel):
    """The communication graph read off the closed loop (docs/theory.md §1, §4)."""

    n: int = Field(description="Number of agents.")
    edges: list[EdgeOut] = Field(description="Edges j → i for every M[i, j] ≠ 0, i ≠ j.")
    roots: list[int] = Field(description="Agents from which every agent is reachable.")
    has_spanning_tree: bool = Field(description="Some agent reaches every agent.")
    rooted_count: int = Field(description="Number of roots.")
    source_components: list[list[int]] = Field(
        description="Strongly connected components no edge enters (two singletons: 2-rooted)."
    )
    kind: Literal["star", "cycle", "line", "tree", "general"] = Field(
        description="Exact shape when it is a named one."
    )
    communication_edges: list[CommunicationEdge] = Field(
        description="The gain's pattern F[i, j] ≠ 0: what each agent must receive (differs "
        "from edges when A is not diagonal)."
    )
    tolerance: float = Field(description="Relative zero tolerance used.")


class VerificationOut(ResponseModel):
    """What was checked on the returned numbers."""

    residual: float = Field(
        description="Relative residual on the returned closed loop M = A + B F: for "
        "/v1/assign (‖M V − V J‖ + ρ‖V‖) / ((‖M‖ + max|λ|)‖V‖), ρ bounding the rounding of M, "
        "so a gain that cancels a large A shows here; above `tolerance` the eigenvalues are not "
        "certified and `notes` says why."
    )
    condition_number: float | None = Field(
        description="cond(V) of the eigenvector matrix, when one was inverted."
    )
    converges: bool | None = Field(
        description="The problem's convergence conditions hold on the actual closed loop; null "
        "when the request poses no formation problem (plain /v1/assign)."
    )
    margin: float | None = Field(
        description="Convergence rate −max Re λ over the non-formation eigenvalues; null when "
        "not applicable."
    )
    is_real: bool = Field(description="The gain is real.")
    tolerance: float = Field(description="Relative tolerance used for zeros and achievability.")
    formation_residual: float | None = Field(
        None, description="‖M f‖ / (‖M‖ ‖f‖) (and the analogue for Problems 2, 3)."
    )
    method: str | None = Field(
        None, description="How convergence was checked: structure, residual or eigensolve."
    )
    notes: list[str] = Field(default_factory=list, description="Anything worth knowing.")


class EdgeRef(RequestModel):
    """An edge ``source → target`` named in a request (agent target uses agent source)."""

    # the paper's Example 2: agent 2 must not use agent 4 (0-based: 3 → 1)
    model_config = ConfigDict(json_schema_extra={"examples": [{"source": 3, "target": 1}]})

    source: int = Field(ge=0, description="0-based agent whose state would be used.")
    target: int = Field(ge=0, description="0-based agent that would use it.")


class EdgePairOut(ResponseModel):
    """An edge ``source → target`` named in a response."""

    source: int = Field(description="0-based agent whose state is used.")
    target: int = Field(description="0-based agent that uses it.")


class SolverStatsOut(ResponseModel):
    """What the convex solver reported."""

    status: str = Field(description="cvxpy status, e.g. optimal.")
    solve_time: float = Field(description="Solver time in seconds.")
    compile_time: float = Field(description="Problem compilation time in seconds.")
    iterations: int | None = Field(description="Solver iterations, when reported.")
    objective: float | None = Field(description="Optimal objective value, when there is one.")


class DesignVerificationOut(VerificationOut):
    """Verification of a formation design, with the predicted limit."""

    left_eigenvector: VectorOut | None = Field(
        None,
        description="w with wᵀ M = 0 and wᵀ f = 1, so x(t) → (wᵀ x(0)) f; null when "
        "it was not computed or the design does not converge.",
    )


class SimulateOptions(RequestModel):
    """Simulate the design from ``x0`` on the grid ``linspace(0, t_final, samples)``."""

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "x0": {"re": [1, 1, 1, 0, -1], "im": [1, -0.5, 0, 1, 1]},
                    "t_final": 10.0,
                    "samples": 201,
                }
            ]
        }
    )

    x0: Vector = Field(description="Initial positions, one complex number per agent.")
    t_final: float = Field(gt=0, le=1e6, description="Final time (the grid starts at 0).")
    samples: int = Field(
        201,
        ge=2,
        description="Number of sample times, end points included. At most the server's "
        "FORMATION_MAX_SAMPLES (default 10000), and samples × agents at most "
        "FORMATION_MAX_TRAJECTORY_VALUES (default 5000000): above either, a 422 "
        "`limit_exceeded` before anything is designed. The limits are settings of the "
        "deployment, so the schema states no maximum.",
    )
    method: Literal["auto", "modal", "star", "cycle", "expm_multiply"] = Field(
        "auto",
        description="How to compute the states: `auto` picks the exact closed form (star, "
        "cycle) or modal solution, expm_multiply for sparse loops. Whether `star`, `cycle` or "
        "`modal` applies depends on the design (docs/service.md, cross-field rules); a team "
        "design takes `auto` or `expm_multiply`.",
    )


class RigidSimulateOptions(SimulateOptions):
    """Simulate the rigid formation (nonlinear: integrated by an ODE solver)."""

    method: Literal["auto", "ode"] = Field(  # type: ignore[assignment]
        "auto", description="The rigid formation is integrated by an ODE solver: `auto` or `ode`."
    )


class TrajectoryOut(ResponseModel):
    """A sampled closed-loop trajectory and how close it ends to the target set.

    See docs/theory.md §9.
    """

    times: RealVectorOut = Field(description="Sample times.")
    states: MatrixOut = Field(description="states[k][i] = x_i(times[k]) (samples × agents).")
    method: str = Field(description="How the states were computed.")
    problem: str | None = Field(description="scalable, rigid, circular, or null (assign).")
    target: str = Field(description="The target set, in words.")
    target_distance: float | None = Field(
        description="Distance of the final state to the target set, relative to its norm."
    )
    limit: VectorOut | None = Field(
        description="The final state predicted from x0 alone, when it can be predicted."
    )
    limit_distance: float | None = Field(
        description="‖x(T) − limit‖ / ‖x(T)‖, when there is a limit."
    )
    metrics: dict[str, Any] = Field(description="Problem-specific final-time numbers.")
    condition: float | None = Field(description="cond(V) when the modal solution factored V.")
    notes: list[str] = Field(description="Why a method was chosen, what could not be predicted.")


class SvgOut(ResponseModel):
    """SVG pictures of the design (``render: svg``)."""

    graph: str = Field(description="The communication graph, agents at the formation's points.")
    trajectory: str | None = Field(
        description="The agents' paths in the plane, when the request also simulated."
    )


RenderField = Annotated[
    Literal["svg"] | None,
    Field(
        description="`svg` adds `svg.graph` (and `svg.trajectory` with `simulate`) to the "
        "answer: pictures drawn by designer.plot."
    ),
]
SimulateField = Annotated[
    SimulateOptions | None,
    Field(description="Also simulate the design and return `trajectory`."),
]
RigidSimulateField = Annotated[
    RigidSimulateOptions | None,
    Field(description="Also simulate the design and return `trajectory`."),
]
