from enum import StrEnum

class TopologyDesignRequestCertificate(StrEnum):
    AUTO = "auto"
    GERSHGORIN = "gershgorin"
    LYAPUNOV = "lyapunov"
    LYAPUNOV_DIAGONAL = "lyapunov_diagonal"
    SPARSE_GERSHGORIN = "sparse_gershgorin"

    def __str__(self) -> str:
        return str(self.value)
