from enum import StrEnum

class DesignResponseProblem(StrEnum):
    CIRCULAR = "circular"
    RIGID = "rigid"
    SCALABLE = "scalable"

    def __str__(self) -> str:
        return str(self.value)
