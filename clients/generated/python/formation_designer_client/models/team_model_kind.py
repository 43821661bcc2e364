from enum import StrEnum

class TeamModelKind(StrEnum):
    DOUBLE_INTEGRATOR = "double_integrator"
    FIRST_ORDER = "first_order"
    INTEGRATOR_CHAIN = "integrator_chain"
    MATRICES = "matrices"

    def __str__(self) -> str:
        return str(self.value)
