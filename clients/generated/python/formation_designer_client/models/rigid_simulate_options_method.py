from enum import StrEnum

class RigidSimulateOptionsMethod(StrEnum):
    AUTO = "auto"
    ODE = "ode"

    def __str__(self) -> str:
        return str(self.value)
