"""The wire forms of requests and answers as the OpenAPI document states them.

Schema-only models (requests are decoded by :mod:`service.wire`; the numpy
field types of :mod:`service.schemas.common` name these as their documented
input) and the few helpers that shape the document for client generators.
The forms are the ones OpenAPI generators map to working code: a union of a
plain JSON array and objects is ``oneOf`` when the array is 1-D (generators
test ``Array.isArray``), and ``anyOf`` of the plain rows and one ``oneOf`` of
objects told apart by ``format`` when it is 2-D; object unions name their
discriminator.  Numbers carry the magnitude cap, arrays ``minItems``.  The
server still reads the forms of earlier versions that are not listed
(``{re, im}`` for a matrix, agents without ``kind``, binary matrices without
``format``): docs/service.md lists them.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, RootModel

from .. import wire

__all__ = [
    "Number",
    "Numbers",
    "Rows",
    "one_of",
    "discriminated",
    "tag_required",
    "BinaryArray",
    "BinaryVector",
    "BinaryMatrix",
    "RealBinaryMatrix",
    "ComplexNumber",
    "ComplexVector",
    "ComplexNumberInput",
    "ComplexVectorInput",
    "DenseMatrix",
    "DenseMatrixInput",
    "RealDenseMatrix",
    "IndexArray",
    "IndexArrayInput",
    "RealArray",
    "RealArrayInput",
    "SparseMatrix",
    "SparseMatrixInput",
    "VectorInput",
    "RealVectorInput",
    "MatrixObject",
    "MatrixInput",
    "RealMatrixObject",
    "RealMatrixInput",
    "ScalarInput",
]


#: a JSON number the server accepts: finite, at most 1e150 in modulus
Number = Annotated[float, Field(ge=-wire.MAX_MAGNITUDE, le=wire.MAX_MAGNITUDE)]
#: a non-empty list of numbers
Numbers = Annotated[list[Number], Field(min_length=1)]
#: a non-empty list of non-empty rows of numbers
Rows = Annotated[list[Numbers], Field(min_length=1)]


def one_of(schema: dict[str, Any]) -> None:
    """Say ``oneOf`` for a union whose members exclude each other (pydantic writes ``anyOf``)."""
    if "anyOf" in schema:
        schema["oneOf"] = schema.pop("anyOf")


def discriminated(field: str, mapping: dict[str, str]) -> Any:
    """``json_schema_extra`` naming the discriminator ``field`` of a union of models.

    ``mapping`` is ``{tag: model name}``; the server tells the members apart the
    same way (and, for forms of earlier versions, without the tag).
    """

    def extra(schema: dict[str, Any]) -> None:
        one_of(schema)
        schema["discriminator"] = {
            "propertyName": field,
            "mapping": {tag: f"#/components/schemas/{name}" for tag, name in mapping.items()},
        }

    return extra


def tag_required(field: str) -> Any:
    """``json_schema_extra`` of a union member: its tag ``field`` required, no default.

    The model gives the tag a default so that bodies of earlier versions
    (without it) still validate; the document asks for it so generators can
    dispatch on it.
    """

    def extra(schema: dict[str, Any]) -> None:
        schema["properties"][field].pop("default", None)
        required = schema.setdefault("required", [])
        if field not in required:
            required.insert(0, field)

    return extra


class BinaryArray(BaseModel):
    """An array in binary form: little-endian, C order, standard padded base64."""

    model_config = ConfigDict(extra="forbid")

    dtype: Literal["float64", "complex128", "int64"] = Field(
        description="Element type: float64 (8 bytes), complex128 (16 bytes: re, im) or int64."
    )
    shape: list[Annotated[int, Field(ge=0)]] = Field(
        description="Array shape, e.g. [n] or [rows, cols] (at most 2 entries in a request)."
    )
    base64: str = Field(description="The raw little-endian bytes in C order, base64-encoded.")


class BinaryVector(BaseModel):
    """A vector in binary form (request): ``shape`` is ``[n]``."""

    model_config = ConfigDict(extra="forbid")

    dtype: Literal["float64", "complex128", "int64"] = Field(
        description="Element type: float64 (8 bytes), complex128 (16 bytes: re, im) or int64."
    )
    shape: list[Annotated[int, Field(ge=1, le=wire.MAX_SHAPE)]] = Field(
        min_length=1, max_length=1, description="[n]: the number of entries."
    )
    base64: str = Field(description="The raw little-endian bytes in C order, base64-encoded.")


class BinaryMatrix(BaseModel):
    """A matrix in binary form, tagged ``format: binary`` (see BinaryArray)."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["binary"] = Field(description="Always `binary`.")
    dtype: Literal["float64", "complex128", "int64"] = Field(
        description="Element type: float64 (8 bytes), complex128 (16 bytes: re, im) or int64."
    )
    shape: list[Annotated[int, Field(ge=1, le=wire.MAX_SHAPE)]] = Field(
        min_length=2, max_length=2, description="[rows, cols]."
    )
    base64: str = Field(description="The raw little-endian bytes in C order, base64-encoded.")


class RealBinaryMatrix(BinaryMatrix):
    """A real matrix in binary form, tagged ``format: binary``."""

    dtype: Literal["float64", "int64"] = Field(  # type: ignore[assignment]
        description="Element type: float64 (8 bytes) or int64."
    )


class ComplexNumber(BaseModel):
    """A complex number ``re + j·im``."""

    model_config = ConfigDict(extra="forbid")

    re: float = Field(description="Real part.")
    im: float = Field(description="Imaginary part.")


class ComplexVector(BaseModel):
    """A complex vector as two real arrays of equal length."""

    model_config = ConfigDict(extra="forbid")

    re: list[float] = Field(description="Real parts.")
    im: list[float] = Field(description="Imaginary parts (same length as re).")


class ComplexNumberInput(BaseModel):
    """A complex number ``re + j·im`` in a request."""

    model_config = ConfigDict(extra="forbid")

    re: Number = Field(description="Real part.")
    im: Number = Field(description="Imaginary part.")


class ComplexVectorInput(BaseModel):
    """A complex vector in a request: two real arrays of equal length."""

    model_config = ConfigDict(extra="forbid")

    re: Numbers = Field(description="Real parts.")
    im: Numbers = Field(description="Imaginary parts (same length as re).")


class DenseMatrix(BaseModel):
    """A dense complex matrix, tagged with ``format: dense``."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["dense"] = Field(description="Always `dense`.")
    re: list[list[float]] = Field(description="Real parts, one list per row.")
    im: list[list[float]] = Field(description="Imaginary parts, same shape as re.")


class DenseMatrixInput(BaseModel):
    """A dense matrix as a request gives it: ``format: dense``, ``re`` and (complex) ``im``."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["dense"] = Field(description="Always `dense`.")
    re: Rows = Field(description="Real parts, one list per row.")
    # optional, not nullable: a real matrix leaves it out
    im: Rows = Field(
        None,  # type: ignore[assignment]  # a schema-only model: never instantiated
        description="Imaginary parts, same shape as re; left out for a real matrix.",
        json_schema_extra=lambda schema: schema.pop("default", None),  # type: ignore[arg-type,misc,return-value]
    )


class RealDenseMatrix(BaseModel):
    """A real matrix as an object: ``format: dense`` and its rows ``re``."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["dense"] = Field(description="Always `dense`.")
    re: Rows = Field(description="The rows.")


class IndexArray(RootModel[list[int] | BinaryArray]):
    """Non-negative integers: a JSON list or the int64 binary form."""

    model_config = ConfigDict(json_schema_extra=one_of)


class IndexArrayInput(RootModel[list[Annotated[int, Field(ge=0)]] | BinaryVector]):
    """Non-negative integers in a request: a JSON list or the int64 binary form."""

    model_config = ConfigDict(json_schema_extra=one_of)


class RealArray(RootModel[list[float] | BinaryArray]):
    """Real numbers: a JSON list or the float64 binary form."""

    model_config = ConfigDict(json_schema_extra=one_of)


class RealArrayInput(RootModel[list[Number] | BinaryVector]):
    """Real numbers in a request: a JSON list or the float64 binary form."""

    model_config = ConfigDict(json_schema_extra=one_of)


class SparseMatrix(BaseModel):
    """A sparse complex matrix in coordinate form (duplicates are summed on input)."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["coo"] = Field(description="Always `coo`.")
    shape: list[int] = Field(description="[rows, cols].")
    row: IndexArray = Field(description="0-based row of each stored entry.")
    col: IndexArray = Field(description="0-based column of each stored entry.")
    re: RealArray = Field(description="Real part of each stored entry.")
    im: RealArray = Field(description="Imaginary part of each stored entry.")


class SparseMatrixInput(BaseModel):
    """A sparse matrix in coordinate form, as a request gives it: ``im`` may be left out
    (a real matrix; duplicates are summed)."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["coo"] = Field(description="Always `coo`.")
    shape: list[Annotated[int, Field(ge=1, le=wire.MAX_SHAPE)]] = Field(
        min_length=2, max_length=2, description="[rows, cols]."
    )
    row: IndexArrayInput = Field(description="0-based row of each stored entry.")
    col: IndexArrayInput = Field(description="0-based column of each stored entry.")
    re: RealArrayInput = Field(description="Real part of each stored entry.")
    # optional, not nullable: the server takes a coo without `im`, not `"im": null`
    im: RealArrayInput = Field(
        None,  # type: ignore[assignment]  # a schema-only model: never instantiated
        description="Imaginary part of each stored entry; left out for a real matrix.",
        json_schema_extra=lambda schema: schema.pop("default", None),  # type: ignore[arg-type,misc,return-value]
    )


class VectorInput(RootModel[Numbers | ComplexVectorInput | BinaryVector]):
    """A vector: a plain array of real numbers, {re, im}, or the binary form."""

    model_config = ConfigDict(json_schema_extra=one_of)


class RealVectorInput(RootModel[Numbers | BinaryVector]):
    """A real vector: a plain array of numbers or the float64 binary form."""

    model_config = ConfigDict(json_schema_extra=one_of)


class MatrixObject(
    RootModel[
        Annotated[
            DenseMatrixInput | SparseMatrixInput | BinaryMatrix, Field(discriminator="format")
        ]
    ]
):
    """A matrix as an object: `format` is `dense` ({re, im}), `coo` or `binary`."""


class MatrixInput(RootModel[Rows | MatrixObject]):
    """A matrix: rows of real numbers, or an object tagged by `format` (dense, coo, binary)."""


class RealMatrixObject(
    RootModel[Annotated[RealDenseMatrix | RealBinaryMatrix, Field(discriminator="format")]]
):
    """A real matrix as an object: `format` is `dense` ({re}) or `binary`."""


class RealMatrixInput(RootModel[Rows | RealMatrixObject]):
    """A real matrix: rows of numbers, or an object tagged by `format` (dense, binary)."""


class ScalarInput(RootModel[Number | ComplexNumberInput]):
    """A number: plain (real) or {re, im}."""

    model_config = ConfigDict(json_schema_extra=one_of)
