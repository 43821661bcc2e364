"""Bodies parsed in a decoder process give exactly what the thread path gives."""

from __future__ import annotations

import anyio
import numpy as np
import pytest

from service.body import BodyDecoder
from service.decoding import JsonBodyError, parse_and_pack
from service.examples import EXAMPLES
from service.settings import Settings

from .helpers import as_binary, decode

SQUARE = next(e for e in EXAMPLES if e.name == "square").body


def test_pack_turns_long_lists_and_binary_into_arrays():
    values = list(range(100))
    status, doc = parse_and_pack(
        b'{"x": %s, "short": [1, 2], "y": %s, "ragged": %s}'
        % (
            str(values).encode(),
            str(as_binary(np.arange(3.0), "float64")).replace("'", '"').encode(),
            str([[1, 2]] * 40 + [[1]] * 40).encode(),
        )
    )
    assert status == "ok"
    assert isinstance(doc["x"], np.ndarray) and doc["x"].tolist() == values
    assert doc["short"] == [1, 2]
    assert isinstance(doc["y"], np.ndarray) and doc["y"].tolist() == [0.0, 1.0, 2.0]
    assert isinstance(doc["ragged"], list)  # left for the validators to reject
    assert parse_and_pack(b'{"x": [1,') == ("json_error", ("unexpected end of data", 9))


def test_decoder_process_parses_and_stops():
    decoder = BodyDecoder(Settings(process_decode_bytes=10))

    async def run():
        doc = await decoder.parse(b'{"a": [' + b"1.5," * 99 + b"2.5]}")
        with pytest.raises(JsonBodyError) as info:
            await decoder.parse(b'{"a": [1, 2, 3, 4, 5, 6]]}')
        return doc, info.value.position

    try:
        doc, position = anyio.run(run)
        assert doc["a"].shape == (100,) and doc["a"][-1] == 2.5
        assert position == 24
        workers = list(decoder._all)
        assert len(workers) == 1 and workers[0].is_alive()
    finally:
        decoder.close()
    assert not workers[0].is_alive()


def test_endpoint_answers_the_same_through_the_decoder_process(client, make_client):
    via_process = make_client(process_decode_bytes=100)
    reference = client.post("/v1/assign", json=SQUARE).json()
    r = via_process.post("/v1/assign", json=SQUARE)
    assert r.status_code == 200, r.text
    np.testing.assert_array_equal(decode(r.json()["gain"]), decode(reference["gain"]))
    bad = via_process.post(
        "/v1/assign", content=b'{"A": ' + b"[0," * 60, headers={"content-type": "application/json"}
    )
    assert bad.status_code == 422 and bad.json()["detail"][0]["type"] == "json_invalid"
    ragged = dict(SQUARE, A=[[0.0] * 4] * 3 + [[0.0] * 3] * 70)
    r = via_process.post("/v1/assign", json=ragged)
    assert r.status_code == 422 and "rectangular" in r.text


def test_decoder_module_stays_light():
    """The decoder process imports service.decoding: numpy and orjson only."""
    import subprocess
    import sys

    code = (
        "import sys, service.decoding; "
        "bad = [m for m in ('fastapi', 'starlette', 'pydantic', 'designer', 'scipy') "
        "if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_lists_of_index_lists_survive_the_decoder_process(make_client):
    """Rectangular integer lists arrive as 2-D arrays from the decoder; groups still validate."""
    n = 130
    body = {
        "agents": {"a": [0.0] * n, "b": [1.0] * n},
        "formation": {"re": [float(k + 1) for k in range(n)], "im": [0.0] * n},
        "groups": [[2 * k, 2 * k + 1] for k in range(n // 2)],
    }
    via_process = make_client(process_decode_bytes=100)
    r = via_process.post("/v1/hierarchical", json=body)
    assert r.status_code == 200, r.text
    assert r.json()["structure"]["groups"] == body["groups"]
