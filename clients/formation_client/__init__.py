"""formation_client: typed Python clients of the formation-designer REST service.

``DesignerClient`` (sync) and ``AsyncDesignerClient`` (async) have one method
per endpoint; they take numpy arrays (complex allowed) and plain values and
return typed results whose matrices are numpy arrays again (sparse gains as
``scipy.sparse.csr_array``).  Errors the service answers with problem+json
raise exceptions named like the designer's (``NotAchievableError``, …) with
``code``, ``detail`` and the offending indices; other statuses raise one
class per status (see :mod:`formation_client.errors`).

The command line ``formation-designer`` lives in :mod:`formation_client.cli`.
"""

from __future__ import annotations

from ._affine import AffineFormation, AffineMap
from ._client import DEFAULT_BASE_URL, DEFAULT_TIMEOUT, AsyncDesignerClient, DesignerClient
from ._jobs import AsyncJob, Job, JobStatus
from ._local import InProcessTransport, local_app
from ._wire import DEFAULT_BINARY_THRESHOLD
from .errors import (
    APIConnectionError,
    APIResponseError,
    APIStatusError,
    APITimeoutError,
    AuthenticationError,
    BadRequestError,
    ConflictError,
    DesignError,
    FormationClientError,
    IllConditionedError,
    InfeasibleDesignError,
    InternalServerError,
    InvalidInputError,
    LimitExceededError,
    MethodNotAllowedError,
    NotAchievableError,
    NotFoundError,
    PayloadTooLargeError,
    PermissionDeniedError,
    RateLimitError,
    RequestValidationError,
    ServiceUnavailableError,
    SolverError,
    UnprocessableEntityError,
)
from .types import (
    Assignment,
    Edge,
    EigenvalueChoice,
    Example,
    FormationDesign,
    Graph,
    Health,
    LinkFailureStudy,
    Prediction,
    Repair,
    Simulation,
    SolverStats,
    TopologyDesign,
    Trajectory,
    Verification,
)

__version__ = "0.1.0"

__all__ = [
    "__version__",
    "DesignerClient",
    "AsyncDesignerClient",
    "DEFAULT_BASE_URL",
    "DEFAULT_TIMEOUT",
    "DEFAULT_BINARY_THRESHOLD",
    "InProcessTransport",
    "local_app",
    # jobs
    "Job",
    "AsyncJob",
    "JobStatus",
    # results
    "Assignment",
    "Edge",
    "EigenvalueChoice",
    "Example",
    "FormationDesign",
    "AffineFormation",
    "AffineMap",
    "Graph",
    "Health",
    "Prediction",
    "Repair",
    "Simulation",
    "LinkFailureStudy",
    "SolverStats",
    "TopologyDesign",
    "Trajectory",
    "Verification",
    # errors
    "FormationClientError",
    "APIConnectionError",
    "APITimeoutError",
    "APIResponseError",
    "APIStatusError",
    "BadRequestError",
    "AuthenticationError",
    "PermissionDeniedError",
    "NotFoundError",
    "MethodNotAllowedError",
    "ConflictError",
    "PayloadTooLargeError",
    "UnprocessableEntityError",
    "RequestValidationError",
    "DesignError",
    "InvalidInputError",
    "NotAchievableError",
    "IllConditionedError",
    "InfeasibleDesignError",
    "SolverError",
    "LimitExceededError",
    "RateLimitError",
    "InternalServerError",
    "ServiceUnavailableError",
]
