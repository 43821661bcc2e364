from enum import StrEnum

class AffineRequestOutput(StrEnum):
    AUTO = "auto"
    DENSE = "dense"
    SPARSE = "sparse"

    def __str__(self) -> str:
        return str(self.value)
