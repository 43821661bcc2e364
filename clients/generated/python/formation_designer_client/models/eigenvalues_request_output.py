from enum import StrEnum

class EigenvaluesRequestOutput(StrEnum):
    AUTO = "auto"
    DENSE = "dense"
    SPARSE = "sparse"

    def __str__(self) -> str:
        return str(self.value)
