from enum import StrEnum

class FormationRequestTopology(StrEnum):
    CUSTOM = "custom"
    CYCLE = "cycle"
    LINE = "line"
    STAR = "star"
    TREE = "tree"

    def __str__(self) -> str:
        return str(self.value)
