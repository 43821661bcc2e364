"""Client methods made from request builders: one builder, a sync and an async method.

A builder (:mod:`formation_client._endpoints`, :mod:`formation_client._affine`, …) has
the signature and docstring of the client method of the same name, with the client's
:class:`~formation_client._endpoints.Options` first, and returns a
:class:`~formation_client._endpoints.Call`.  :func:`sync_method` and
:func:`async_method` make ``DesignerClient``'s and ``AsyncDesignerClient``'s method
from it: build the call, send it (``self._send``), parse the answer.  The methods of
the table's endpoints are listed in the generated :mod:`formation_client._table`.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Coroutine
from typing import Any, Concatenate, ParamSpec, Protocol, TypeVar

from ._endpoints import Call, Options

__all__ = ["Builder", "Sender", "AsyncSender", "sync_method", "async_method"]

T = TypeVar("T")
P = ParamSpec("P")

Builder = Callable[Concatenate[Options, P], Call[T]]


class Sender(Protocol):
    """What a sync method needs of its client: the options and ``_send``."""

    _opts: Options

    def _send(self, call: Call[T]) -> T: ...


class AsyncSender(Protocol):
    """What an async method needs of its client: the options and an awaitable ``_send``."""

    _opts: Options

    async def _send(self, call: Call[T]) -> T: ...


def _as_method(method: Any, builder: Callable[..., Any], doc: str | None) -> None:
    """Give ``method`` the public face of ``builder``: name, docstring, signature.

    The signature is the builder's with ``self`` for its ``opts`` and the
    parsed result type for ``Call[...]`` (what ``help``, ``inspect`` and
    editors show; the annotations stay strings, as everywhere in the package).
    """
    sig = inspect.signature(builder)
    params = list(sig.parameters.values())
    returned = str(sig.return_annotation)
    if not (returned.startswith("Call[") and returned.endswith("]")):
        raise TypeError(f"{builder.__name__}: a builder returns Call[...], not {returned}.")
    returned = returned[len("Call[") : -1]
    self_param = inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD)
    method.__name__ = builder.__name__
    method.__qualname__ = builder.__name__  # completed with the class name by the client
    method.__module__ = "formation_client._client"
    method.__doc__ = doc
    method.__signature__ = sig.replace(
        parameters=[self_param, *params[1:]], return_annotation=returned
    )
    method.__annotations__ = {
        **{k: v for k, v in builder.__annotations__.items() if k not in ("opts", "return")},
        "return": returned,
    }
    method._builder = builder


def sync_method(builder: Builder[P, T]) -> Callable[Concatenate[Sender, P], T]:
    """The ``DesignerClient`` method of an endpoint: build the call, send it, parse."""

    def method(self: Sender, /, *args: P.args, **kwargs: P.kwargs) -> T:
        return self._send(builder(self._opts, *args, **kwargs))

    _as_method(method, builder, builder.__doc__)
    return method


def async_method(
    builder: Builder[P, T],
) -> Callable[Concatenate[AsyncSender, P], Coroutine[Any, Any, T]]:
    """The ``AsyncDesignerClient`` method of an endpoint (the same call, awaited)."""

    async def method(self: AsyncSender, /, *args: P.args, **kwargs: P.kwargs) -> T:
        return await self._send(builder(self._opts, *args, **kwargs))

    _as_method(method, builder, f"See :meth:`DesignerClient.{builder.__name__}`.")
    return method
