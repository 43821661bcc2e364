from enum import StrEnum

class RepairRequestMethod(StrEnum):
    CONVEX = "convex"
    PSEUDOINVERSE = "pseudoinverse"

    def __str__(self) -> str:
        return str(self.value)
