""" Contains all the data models used in inputs/outputs """

from .affine_map_out import AffineMapOut
from .affine_pose import AffinePose
from .affine_request import AffineRequest
from .affine_request_encoding import AffineRequestEncoding
from .affine_request_output import AffineRequestOutput
from .affine_response import AffineResponse
from .affine_simulate import AffineSimulate
from .affine_trajectory_out import AffineTrajectoryOut
from .affine_verification_out import AffineVerificationOut
from .affine_verification_out_dense_type_0 import AffineVerificationOutDenseType0
from .assign_replay import AssignReplay
from .assign_request import AssignRequest
from .assign_request_encoding import AssignRequestEncoding
from .assign_request_output import AssignRequestOutput
from .assign_response import AssignResponse
from .binary_array import BinaryArray
from .binary_array_dtype import BinaryArrayDtype
from .binary_matrix import BinaryMatrix
from .binary_matrix_dtype import BinaryMatrixDtype
from .binary_vector import BinaryVector
from .binary_vector_dtype import BinaryVectorDtype
from .circular_replay import CircularReplay
from .circular_request import CircularRequest
from .circular_request_encoding import CircularRequestEncoding
from .circular_request_output import CircularRequestOutput
from .communication_edge import CommunicationEdge
from .complex_number import ComplexNumber
from .complex_number_input import ComplexNumberInput
from .complex_vector import ComplexVector
from .complex_vector_input import ComplexVectorInput
from .dense_matrix import DenseMatrix
from .dense_matrix_input import DenseMatrixInput
from .design_response import DesignResponse
from .design_response_extras import DesignResponseExtras
from .design_response_problem import DesignResponseProblem
from .design_response_structure import DesignResponseStructure
from .design_verification_out import DesignVerificationOut
from .diagonal_agents import DiagonalAgents
from .double_integrator_model import DoubleIntegratorModel
from .edge_out import EdgeOut
from .edge_pair_out import EdgePairOut
from .edge_ref import EdgeRef
from .eigenvalues_request import EigenvaluesRequest
from .eigenvalues_request_encoding import EigenvaluesRequestEncoding
from .eigenvalues_request_gain_norm import EigenvaluesRequestGainNorm
from .eigenvalues_request_objective import EigenvaluesRequestObjective
from .eigenvalues_request_output import EigenvaluesRequestOutput
from .eigenvalues_response import EigenvaluesResponse
from .example_list import ExampleList
from .example_out import ExampleOut
from .example_out_body import ExampleOutBody
from .failure_case import FailureCase
from .first_order_model import FirstOrderModel
from .fixed_eigenvalue import FixedEigenvalue
from .formation_replay import FormationReplay
from .formation_request import FormationRequest
from .formation_request_encoding import FormationRequestEncoding
from .formation_request_output import FormationRequestOutput
from .formation_request_topology import FormationRequestTopology
from .graph_out import GraphOut
from .graph_out_kind import GraphOutKind
from .health_out import HealthOut
from .hierarchical_replay import HierarchicalReplay
from .hierarchical_request import HierarchicalRequest
from .hierarchical_request_encoding import HierarchicalRequestEncoding
from .hierarchical_request_leaders import HierarchicalRequestLeaders
from .hierarchical_request_local import HierarchicalRequestLocal
from .hierarchical_request_output import HierarchicalRequestOutput
from .http_validation_error import HTTPValidationError
from .integrator_chain_model import IntegratorChainModel
from .job_links import JobLinks
from .job_list import JobList
from .job_out import JobOut
from .job_out_error_type_0 import JobOutErrorType0
from .job_out_status import JobOutStatus
from .job_progress import JobProgress
from .job_request import JobRequest
from .job_request_body import JobRequestBody
from .job_request_endpoint import JobRequestEndpoint
from .kept_design import KeptDesign
from .kept_design_answer import KeptDesignAnswer
from .kept_design_request import KeptDesignRequest
from .link_failure_request import LinkFailureRequest
from .link_failure_response import LinkFailureResponse
from .link_failure_response_nominal import LinkFailureResponseNominal
from .link_failure_response_summary import LinkFailureResponseSummary
from .matrices_model import MatricesModel
from .matrix_agents import MatrixAgents
from .predict_request import PredictRequest
from .predict_response import PredictResponse
from .problem import Problem
from .projected_column_out import ProjectedColumnOut
from .real_binary_matrix import RealBinaryMatrix
from .real_binary_matrix_dtype import RealBinaryMatrixDtype
from .real_binary_out import RealBinaryOut
from .real_dense_matrix import RealDenseMatrix
from .real_dense_out import RealDenseOut
from .real_stack_dense_out import RealStackDenseOut
from .repair_request import RepairRequest
from .repair_request_certificate import RepairRequestCertificate
from .repair_request_encoding import RepairRequestEncoding
from .repair_request_method import RepairRequestMethod
from .repair_request_output import RepairRequestOutput
from .repair_response import RepairResponse
from .repair_response_certificate_type_0 import RepairResponseCertificateType0
from .rigid_replay import RigidReplay
from .rigid_request import RigidRequest
from .rigid_request_encoding import RigidRequestEncoding
from .rigid_request_output import RigidRequestOutput
from .rigid_simulate_options import RigidSimulateOptions
from .rigid_simulate_options_method import RigidSimulateOptionsMethod
from .simulate_options import SimulateOptions
from .simulate_options_method import SimulateOptionsMethod
from .simulate_request import SimulateRequest
from .simulate_request_encoding import SimulateRequestEncoding
from .simulate_request_method import SimulateRequestMethod
from .simulate_response import SimulateResponse
from .solver_stats_out import SolverStatsOut
from .sparse_matrix import SparseMatrix
from .sparse_matrix_input import SparseMatrixInput
from .svg_out import SvgOut
from .team_agents import TeamAgents
from .topology_design_replay import TopologyDesignReplay
from .topology_design_request import TopologyDesignRequest
from .topology_design_request_certificate import TopologyDesignRequestCertificate
from .topology_design_request_encoding import TopologyDesignRequestEncoding
from .topology_design_request_objective import TopologyDesignRequestObjective
from .topology_design_request_output import TopologyDesignRequestOutput
from .trajectory_out import TrajectoryOut
from .trajectory_out_metrics import TrajectoryOutMetrics
from .validation_error import ValidationError
from .validation_error_context import ValidationErrorContext
from .verification_out import VerificationOut

__all__ = (
    "AffineMapOut",
    "AffinePose",
    "AffineRequest",
    "AffineRequestEncoding",
    "AffineRequestOutput",
    "AffineResponse",
    "AffineSimulate",
    "AffineTrajectoryOut",
    "AffineVerificationOut",
    "AffineVerificationOutDenseType0",
    "AssignReplay",
    "AssignRequest",
    "AssignRequestEncoding",
    "AssignRequestOutput",
    "AssignResponse",
    "BinaryArray",
    "BinaryArrayDtype",
    "BinaryMatrix",
    "BinaryMatrixDtype",
    "BinaryVector",
    "BinaryVectorDtype",
    "CircularReplay",
    "CircularRequest",
    "CircularRequestEncoding",
    "CircularRequestOutput",
    "CommunicationEdge",
    "ComplexNumber",
    "ComplexNumberInput",
    "ComplexVector",
    "ComplexVectorInput",
    "DenseMatrix",
    "DenseMatrixInput",
    "DesignResponse",
    "DesignResponseExtras",
    "DesignResponseProblem",
    "DesignResponseStructure",
    "DesignVerificationOut",
    "DiagonalAgents",
    "DoubleIntegratorModel",
    "EdgeOut",
    "EdgePairOut",
    "EdgeRef",
    "EigenvaluesRequest",
    "EigenvaluesRequestEncoding",
    "EigenvaluesRequestGainNorm",
    "EigenvaluesRequestObjective",
    "EigenvaluesRequestOutput",
    "EigenvaluesResponse",
    "ExampleList",
    "ExampleOut",
    "ExampleOutBody",
    "FailureCase",
    "FirstOrderModel",
    "FixedEigenvalue",
    "FormationReplay",
    "FormationRequest",
    "FormationRequestEncoding",
    "FormationRequestOutput",
    "FormationRequestTopology",
    "GraphOut",
    "GraphOutKind",
    "HealthOut",
    "HierarchicalReplay",
    "HierarchicalRequest",
    "HierarchicalRequestEncoding",
    "HierarchicalRequestLeaders",
    "HierarchicalRequestLocal",
    "HierarchicalRequestOutput",
    "HTTPValidationError",
    "IntegratorChainModel",
    "JobLinks",
    "JobList",
    "JobOut",
    "JobOutErrorType0",
    "JobOutStatus",
    "JobProgress",
    "JobRequest",
    "JobRequestBody",
    "JobRequestEndpoint",
    "KeptDesign",
    "KeptDesignAnswer",
    "KeptDesignRequest",
    "LinkFailureRequest",
    "LinkFailureResponse",
    "LinkFailureResponseNominal",
    "LinkFailureResponseSummary",
    "MatricesModel",
    "MatrixAgents",
    "PredictRequest",
    "PredictResponse",
    "Problem",
    "ProjectedColumnOut",
    "RealBinaryMatrix",
    "RealBinaryMatrixDtype",
    "RealBinaryOut",
    "RealDenseMatrix",
    "RealDenseOut",
    "RealStackDenseOut",
    "RepairRequest",
    "RepairRequestCertificate",
    "RepairRequestEncoding",
    "RepairRequestMethod",
    "RepairRequestOutput",
    "RepairResponse",
    "RepairResponseCertificateType0",
    "RigidReplay",
    "RigidRequest",
    "RigidRequestEncoding",
    "RigidRequestOutput",
    "RigidSimulateOptions",
    "RigidSimulateOptionsMethod",
    "SimulateOptions",
    "SimulateOptionsMethod",
    "SimulateRequest",
    "SimulateRequestEncoding",
    "SimulateRequestMethod",
    "SimulateResponse",
    "SolverStatsOut",
    "SparseMatrix",
    "SparseMatrixInput",
    "SvgOut",
    "TeamAgents",
    "TopologyDesignReplay",
    "TopologyDesignRequest",
    "TopologyDesignRequestCertificate",
    "TopologyDesignRequestEncoding",
    "TopologyDesignRequestObjective",
    "TopologyDesignRequestOutput",
    "TrajectoryOut",
    "TrajectoryOutMetrics",
    "ValidationError",
    "ValidationErrorContext",
    "VerificationOut",
)
