"""The sync and async clients are one description of each endpoint, sent two ways.

Every endpoint method of ``DesignerClient`` and ``AsyncDesignerClient`` is made
from the builder of the same name in ``formation_client._endpoints``; these
tests check that the two classes expose the same methods with the builder's
signature (``self`` for its options) and that both send the same request.
"""

from __future__ import annotations

import asyncio
import inspect

import httpx
import numpy as np
import pytest

import formation_client as fc
from formation_client import _endpoints as ep
from tests import paper_data as paper


def _public(cls) -> dict[str, object]:
    """The class's methods, its table of endpoints' (formation_client._table) included."""
    return {
        name: value
        for owner in cls.__mro__[: cls.__mro__.index(fc._client._Base)]
        for name, value in vars(owner).items()
        if not name.startswith("_") and inspect.isfunction(value)
    }


def test_both_clients_have_one_method_per_endpoint_with_the_builders_signature():
    sync, asyn = _public(fc.DesignerClient), _public(fc.AsyncDesignerClient)
    builders = fc._client.BUILDERS
    # run_example and the jobs (submit, job) are written by hand, the same in both
    by_hand = {"run_example", "submit", "job"}
    assert set(sync) - {"close"} == set(asyn) - {"aclose"} == set(builders) | by_hand
    for name, builder in builders.items():
        expected = list(inspect.signature(builder).parameters.values())[1:]
        for method in (sync[name], asyn[name]):
            params = list(inspect.signature(method).parameters.values())
            assert params[0].name == "self" and params[1:] == expected, name
            assert method.__qualname__.endswith(f"DesignerClient.{name}")
        returned = inspect.signature(builder).return_annotation
        assert returned == f"Call[{inspect.signature(sync[name]).return_annotation}]"
        assert inspect.signature(asyn[name]).return_annotation == (
            inspect.signature(sync[name]).return_annotation
        )
        assert not inspect.iscoroutinefunction(sync[name])
        assert inspect.iscoroutinefunction(asyn[name])
        assert sync[name].__doc__ == builder.__doc__ and builder.__doc__.strip()
        assert asyn[name].__doc__ == f"See :meth:`DesignerClient.{name}`."


def test_sync_and_async_clients_send_the_same_request():
    seen: list[httpx.Request] = []
    answer = {"graph": {"n": 4, "edges": [], "roots": [0]}}

    def handler(request: httpx.Request) -> httpx.Response:
        seen.append(request)
        return httpx.Response(200, json=answer)

    with httpx.Client(transport=httpx.MockTransport(handler), base_url="http://svc") as http:
        got = fc.DesignerClient(http_client=http, api_key="k").predict_edges(
            paper.SQUARE_EIG, paper.SQUARE_V, tol=1e-8
        )

    async def main():
        transport = httpx.MockTransport(handler)
        async with httpx.AsyncClient(transport=transport, base_url="http://svc") as http:
            client = fc.AsyncDesignerClient(http_client=http, api_key="k")
            return await client.predict_edges(paper.SQUARE_EIG, paper.SQUARE_V, tol=1e-8)

    got_async = asyncio.run(main())
    first, second = seen
    assert (first.method, str(first.url)) == (second.method, str(second.url))
    assert first.url.path == "/v1/topology/predict" and first.content == second.content
    assert first.headers["authorization"] == second.headers["authorization"] == "Bearer k"
    assert got.graph.n == got_async.graph.n == 4
    np.testing.assert_array_equal(got.graph.roots, got_async.graph.roots)


def test_a_builder_that_does_not_return_a_call_is_refused():
    def broken(opts: ep.Options) -> int:
        return 0

    with pytest.raises(TypeError, match=r"broken: a builder returns Call\[\.\.\.\], not int\."):
        fc._client._sync(broken)  # type: ignore[arg-type]
