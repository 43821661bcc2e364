from enum import StrEnum

class EigenvaluesRequestObjective(StrEnum):
    GAIN = "gain"
    MARGIN = "margin"
    SPARSITY = "sparsity"

    def __str__(self) -> str:
        return str(self.value)
