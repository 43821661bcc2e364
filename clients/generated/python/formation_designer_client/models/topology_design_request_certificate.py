from enum import StrEnum

class TopologyDesignRequestCertificate(StrEnum):
    AUTO = "auto"
    GERSHGORIN = "gershgorin"
    LYAPUNOV = "lyapunov"
    SPARSE_GERSHGORIN = "sparse_gershgorin"

    def __str__(self) -> str:
        return str(self.value)
