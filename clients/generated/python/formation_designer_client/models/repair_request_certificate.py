from enum import StrEnum

class RepairRequestCertificate(StrEnum):
    AUTO = "auto"
    GERSHGORIN = "gershgorin"
    LYAPUNOV = "lyapunov"
    SPARSE_GERSHGORIN = "sparse_gershgorin"

    def __str__(self) -> str:
        return str(self.value)
