from enum import StrEnum

class TopologyDesignRequestObjective(StrEnum):
    GAIN = "gain"
    MARGIN = "margin"

    def __str__(self) -> str:
        return str(self.value)
