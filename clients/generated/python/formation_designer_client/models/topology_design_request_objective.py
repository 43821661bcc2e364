from enum import StrEnum

class TopologyDesignRequestObjective(StrEnum):
    COST = "cost"
    GAIN = "gain"
    LINKS = "links"
    MARGIN = "margin"

    def __str__(self) -> str:
        return str(self.value)
