from enum import StrEnum

class SimulateOptionsMethod(StrEnum):
    AUTO = "auto"
    CYCLE = "cycle"
    EXPM_MULTIPLY = "expm_multiply"
    MODAL = "modal"
    STAR = "star"

    def __str__(self) -> str:
        return str(self.value)
