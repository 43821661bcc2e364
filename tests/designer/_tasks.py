"""Module-level task functions for tests of designer.parallel (picklable by a spawned worker)."""

from __future__ import annotations

import os

from designer.errors import InvalidInputError


def square(x: int) -> int:
    return x * x


def pid_and_square(x: int) -> tuple[int, int]:
    return os.getpid(), x * x


def fail_on_three(x: int) -> int:
    if x == 3:
        raise InvalidInputError("three is not allowed here", value=x)
    return x
