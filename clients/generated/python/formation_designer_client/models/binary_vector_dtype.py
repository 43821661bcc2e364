from enum import StrEnum

class BinaryVectorDtype(StrEnum):
    COMPLEX128 = "complex128"
    FLOAT64 = "float64"
    INT64 = "int64"

    def __str__(self) -> str:
        return str(self.value)
