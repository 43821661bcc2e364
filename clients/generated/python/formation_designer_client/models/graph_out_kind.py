from enum import StrEnum

class GraphOutKind(StrEnum):
    CYCLE = "cycle"
    GENERAL = "general"
    LINE = "line"
    STAR = "star"
    TREE = "tree"

    def __str__(self) -> str:
        return str(self.value)
