"""The public functions' historical call forms, translated to the one API (private).

The library, the Python client, the command line and the JSON wire name their
arguments alike (docs/library.md, "One API"): ``formation(agents, formation, …)``,
``rigid_formation(agents, formation, size)``, ``repair(agents, gain, forbidden)``,
``simulate(design, x0, t_final, samples=…)``, ``affine_formation(positions,
agents=…, allowed_links=…)``, ``link_failures(design, …)``.  The library took
other names before — ``formation(a, b, f)``, ``rigid_formation(a, b, f, d)``,
``repair(A, B, design_or_gain, forbidden)``, ``simulate(design, x0, t=…)``,
``affine_formation(P, a=…, b=…, allowed=…)``, ``link_failures(M, f, A=…)`` — and
those calls keep working: :func:`historical` wraps a function written with the
new signature and rewrites a call made the old way (more positionals than the
new signature has, or an old keyword) into the new names before the call.

A call made the new way costs one length test and one set test (about 0.6 µs with
the wrapper's call); the whole old head given by position is regrouped by slices
(about 1 µs), any other old form translated through dictionaries (about 3 µs).
:func:`inspect.signature` and the docstring are the new function's.
Grouped old parameters become one tuple: ``(a, b)`` for ``agents``, ``(M, f, A)``
for ``link_failures``' closed-loop form, which the functions' parsers
(:func:`designer.agents.as_agents`, …) accept as documented.
"""

from __future__ import annotations

import functools
import inspect
import types
from collections.abc import Callable
from typing import Any, ParamSpec, TypeVar, cast

__all__ = ["historical"]

P = ParamSpec("P")
R = TypeVar("R")


def _names(text: str) -> tuple[str, ...]:
    return tuple(n.strip() for n in text.split(",") if n.strip())


def _positional_pack(
    positional: tuple[str, ...], groups: dict[str, tuple[str, ...]], new_positional: list[str]
) -> tuple[int | slice, ...]:
    """Where each new positional comes from in the old positional head, or ``()`` if not so."""
    pack: list[int | slice] = []
    at = 0
    for target in new_positional:
        if at == len(positional):
            break
        sources = groups.get(target)
        if sources is None or positional[at : at + len(sources)] != sources:
            return ()
        pack.append(at if len(sources) == 1 else slice(at, at + len(sources)))
        at += len(sources)
    return tuple(pack) if at == len(positional) else ()


def historical(old: str, **new: str) -> Callable[[Callable[P, R]], Callable[P, R]]:
    """Accept the old call form ``old`` of the decorated function as well as its own.

    Parameters
    ----------
    old : str
        The old leading parameters, e.g. ``"a_or_A, b_or_B, f"``; names after a
        ``*`` were keyword-only (``"P, *, a, b, allowed"``).
    **new : str
        For each new parameter, the old ones it replaces: ``agents="a_or_A,
        b_or_B"`` (several: passed as one tuple, ``None`` for those not given)
        or ``formation="f"`` (one: passed as is).

    Returns
    -------
    callable
        The decorator.  The wrapped function keeps its name, docstring,
        signature (``__wrapped__``) and module globals (so that doctest finds
        its examples).
    """
    head, _, keyword_only = old.partition("*")
    positional = _names(head)
    old_names = frozenset(positional + _names(keyword_only))
    groups = {name: _names(sources) for name, sources in new.items()}
    unknown = {s for sources in groups.values() for s in sources} - old_names
    if unknown:
        raise ValueError(f"historical: {sorted(unknown)} are not in {old!r}")
    # an old keyword that is not also a new name marks a call made the old way
    triggers = frozenset(old_names - set(groups))

    def decorate(function: Callable[P, R]) -> Callable[P, R]:
        params = inspect.signature(function).parameters.values()
        new_positional = [p.name for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
        n_new = len(new_positional)
        name = function.__name__
        # the commonest old call, the whole old head by position (formation(a, b, f)): its
        # new positionals are slices of it, ((a, b), f), with no dictionaries built
        pack = _positional_pack(positional, groups, new_positional)
        blocked = triggers | set(new_positional)

        plan = tuple(groups.items())

        def translate(args: tuple[Any, ...], kwargs: dict[str, Any]) -> dict[str, Any]:
            if len(args) > len(positional):
                raise TypeError(
                    f"{name}() takes at most {len(positional)} positional arguments "
                    f"({len(args)} given)"
                )
            given = dict(zip(positional, args, strict=False))
            rest: dict[str, Any] = {}
            for key, value in kwargs.items():
                if key not in old_names:
                    rest[key] = value
                elif key in given:
                    raise TypeError(f"{name}() got multiple values for argument {key!r}")
                else:
                    given[key] = value
            for target, sources in plan:
                if len(sources) == 1:
                    if sources[0] not in given:
                        continue
                    value = given[sources[0]]
                else:
                    if given.keys().isdisjoint(sources):
                        continue
                    value = tuple([given.get(s) for s in sources])
                if target in rest:
                    raise TypeError(f"{name}() got multiple values for argument {target!r}")
                rest[target] = value
            return rest

        run: Callable[..., Any] = function

        def call(*args: Any, **kwargs: Any) -> Any:
            if len(args) <= n_new and (not kwargs or triggers.isdisjoint(kwargs)):
                return run(*args, **kwargs)
            if pack and len(args) == len(positional) and blocked.isdisjoint(kwargs):
                return run(*[args[k] for k in pack], **kwargs)
            return run(**translate(args, kwargs))

        # the wrapper lives in the function's own module (its __globals__): doctest
        # collects a module's functions by their globals
        module_globals = getattr(function, "__globals__", call.__globals__)
        wrapper = types.FunctionType(call.__code__, module_globals, name, None, call.__closure__)
        functools.update_wrapper(wrapper, function)
        wrapper.__historical__ = old  # type: ignore[attr-defined]
        return cast(Callable[P, R], wrapper)

    return decorate
