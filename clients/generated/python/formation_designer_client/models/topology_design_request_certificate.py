from enum import StrEnum

class TopologyDesignRequestCertificate(StrEnum):
    GERSHGORIN = "gershgorin"
    LYAPUNOV = "lyapunov"

    def __str__(self) -> str:
        return str(self.value)
