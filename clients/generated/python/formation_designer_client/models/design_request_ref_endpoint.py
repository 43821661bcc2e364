from enum import StrEnum

class DesignRequestRefEndpoint(StrEnum):
    VALUE_0 = "/v1/assign"
    VALUE_1 = "/v1/formations"
    VALUE_2 = "/v1/formations/rigid"
    VALUE_3 = "/v1/formations/circular"
    VALUE_4 = "/v1/hierarchical"
    VALUE_5 = "/v1/topology/design"

    def __str__(self) -> str:
        return str(self.value)
