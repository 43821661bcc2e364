from enum import StrEnum

class EigenvaluesRequestGainNorm(StrEnum):
    FRO = "fro"
    MAX = "max"

    def __str__(self) -> str:
        return str(self.value)
