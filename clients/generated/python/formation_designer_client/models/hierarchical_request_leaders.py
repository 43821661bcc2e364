from enum import StrEnum

class HierarchicalRequestLeaders(StrEnum):
    CYCLE = "cycle"
    DENSE = "dense"
    LINE = "line"
    STAR = "star"
    TREE = "tree"

    def __str__(self) -> str:
        return str(self.value)
