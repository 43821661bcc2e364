"""Independent wire helpers for the service tests (not using service.wire)."""

from __future__ import annotations

import base64
from typing import Any

import numpy as np


def _binary(value: dict[str, Any]) -> np.ndarray:
    dtype = {"float64": "<f8", "complex128": "<c16", "int64": "<i8"}[value["dtype"]]
    return np.frombuffer(base64.b64decode(value["base64"]), dtype=dtype).reshape(value["shape"])


def decode(value: Any) -> np.ndarray:
    """Decode any wire array of a response, written independently of service.wire."""
    if isinstance(value, dict) and "base64" in value:
        return _binary(value)
    if isinstance(value, dict) and value.get("format") == "coo":
        rows, cols = value["shape"]
        out = np.zeros((rows, cols), dtype=complex)
        parts = [decode(value[k]) for k in ("row", "col", "re", "im")]
        for i, j, re, im in zip(*parts, strict=True):
            out[int(i), int(j)] += re + 1j * im
        return out
    if isinstance(value, dict) and "im" not in value:  # a real matrix, {format: dense, re}
        return np.asarray(value["re"], dtype=float)
    if isinstance(value, dict):
        return np.asarray(value["re"], dtype=float) + 1j * np.asarray(value["im"], dtype=float)
    return np.asarray(value, dtype=float)


def as_wire(arr: Any) -> dict[str, Any]:
    """A numpy array in the {re, im} form (for request bodies)."""
    a = np.asarray(arr, dtype=complex)
    return {"re": a.real.tolist(), "im": a.imag.tolist()}


def as_binary(arr: Any, dtype: str = "complex128") -> dict[str, Any]:
    np_dtype = {"float64": "<f8", "complex128": "<c16", "int64": "<i8"}[dtype]
    a = np.ascontiguousarray(arr, dtype=np_dtype)
    text = base64.b64encode(a.tobytes()).decode()
    return {"dtype": dtype, "shape": list(a.shape), "base64": text}
