from enum import StrEnum

class JobRequestEndpoint(StrEnum):
    VALUE_0 = "/v1/assign"
    VALUE_1 = "/v1/formations"
    VALUE_10 = "/v1/simulate"
    VALUE_11 = "/v1/studies/link-failures"
    VALUE_2 = "/v1/formations/rigid"
    VALUE_3 = "/v1/formations/circular"
    VALUE_4 = "/v1/formations/affine"
    VALUE_5 = "/v1/hierarchical"
    VALUE_6 = "/v1/topology/predict"
    VALUE_7 = "/v1/topology/eigenvalues"
    VALUE_8 = "/v1/topology/design"
    VALUE_9 = "/v1/repair"

    def __str__(self) -> str:
        return str(self.value)
