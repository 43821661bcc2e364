""" Contains all the data models used in inputs/outputs """

from .assign_request import AssignRequest
from .assign_request_encoding import AssignRequestEncoding
from .assign_request_output import AssignRequestOutput
from .assign_response import AssignResponse
from .binary_array import BinaryArray
from .binary_array_dtype import BinaryArrayDtype
from .communication_edge import CommunicationEdge
from .complex_matrix import ComplexMatrix
from .complex_number import ComplexNumber
from .complex_vector import ComplexVector
from .dense_matrix import DenseMatrix
from .design_verification_out import DesignVerificationOut
from .diagonal_agents import DiagonalAgents
from .edge_out import EdgeOut
from .edge_pair_out import EdgePairOut
from .edge_ref import EdgeRef
from .example_list import ExampleList
from .example_out import ExampleOut
from .example_out_body import ExampleOutBody
from .graph_out import GraphOut
from .graph_out_kind import GraphOutKind
from .health_out import HealthOut
from .http_validation_error import HTTPValidationError
from .matrix_agents import MatrixAgents
from .predict_request import PredictRequest
from .predict_response import PredictResponse
from .problem import Problem
from .projected_column_out import ProjectedColumnOut
from .repair_request import RepairRequest
from .repair_request_encoding import RepairRequestEncoding
from .repair_request_method import RepairRequestMethod
from .repair_request_output import RepairRequestOutput
from .repair_response import RepairResponse
from .repair_response_certificate_type_0 import RepairResponseCertificateType0
from .solver_stats_out import SolverStatsOut
from .sparse_matrix import SparseMatrix
from .validation_error import ValidationError
from .validation_error_context import ValidationErrorContext
from .verification_out import VerificationOut

__all__ = (
    "AssignRequest",
    "AssignRequestEncoding",
    "AssignRequestOutput",
    "AssignResponse",
    "BinaryArray",
    "BinaryArrayDtype",
    "CommunicationEdge",
    "ComplexMatrix",
    "ComplexNumber",
    "ComplexVector",
    "DenseMatrix",
    "DesignVerificationOut",
    "DiagonalAgents",
    "EdgeOut",
    "EdgePairOut",
    "EdgeRef",
    "ExampleList",
    "ExampleOut",
    "ExampleOutBody",
    "GraphOut",
    "GraphOutKind",
    "HealthOut",
    "HTTPValidationError",
    "MatrixAgents",
    "PredictRequest",
    "PredictResponse",
    "Problem",
    "ProjectedColumnOut",
    "RepairRequest",
    "RepairRequestEncoding",
    "RepairRequestMethod",
    "RepairRequestOutput",
    "RepairResponse",
    "RepairResponseCertificateType0",
    "SolverStatsOut",
    "SparseMatrix",
    "ValidationError",
    "ValidationErrorContext",
    "VerificationOut",
)
