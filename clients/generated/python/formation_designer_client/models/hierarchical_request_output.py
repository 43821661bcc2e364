from enum import StrEnum

class HierarchicalRequestOutput(StrEnum):
    AUTO = "auto"
    DENSE = "dense"
    SPARSE = "sparse"

    def __str__(self) -> str:
        return str(self.value)
