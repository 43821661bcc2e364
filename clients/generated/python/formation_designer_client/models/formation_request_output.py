from enum import StrEnum

class FormationRequestOutput(StrEnum):
    AUTO = "auto"
    DENSE = "dense"
    SPARSE = "sparse"

    def __str__(self) -> str:
        return str(self.value)
