from enum import StrEnum

class HierarchicalRequestLocal(StrEnum):
    DENSE = "dense"
    LINE = "line"
    STAR = "star"
    TREE = "tree"

    def __str__(self) -> str:
        return str(self.value)
