"""Stored JSON with its large arrays in binary (service.jobs.packing) reads back byte for byte."""

from __future__ import annotations

import base64
import zlib

import orjson
from hypothesis import given
from hypothesis import strategies as st

from scripts.jobs_memory import star_body
from service.jobs.packing import MAGIC, MIN_NUMBERS, pack, unpack
from service.jobs.store import open_store

floats = st.floats(allow_nan=False, allow_infinity=False)
ints = st.integers(min_value=-(2**63), max_value=2**64 - 1)  # above int64: left as text
numbers = st.one_of(
    st.lists(floats, min_size=MIN_NUMBERS, max_size=200),
    st.lists(ints, min_size=MIN_NUMBERS, max_size=200),
    st.lists(st.one_of(floats, ints), min_size=MIN_NUMBERS, max_size=100),  # mixed: text
    st.lists(st.lists(floats, min_size=3, max_size=3), min_size=1, max_size=40),  # 2-D
)
binary = st.binary(min_size=0, max_size=300).map(
    lambda b: {"dtype": "float64", "shape": [len(b)], "base64": base64.b64encode(b).decode()}
)
leaves = st.one_of(st.none(), st.booleans(), floats, ints, st.text(max_size=20), numbers, binary)
documents = st.recursive(
    leaves,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5), st.dictionaries(st.text(max_size=8), inner, max_size=5)
    ),
    max_leaves=20,
)


@given(documents)
def test_any_document_reads_back_exactly(document):
    text = orjson.dumps(document)
    assert unpack(pack(text)) == text


def test_placeholder_lookalikes_and_bad_base64_stay_text():
    tricky = {"\u0000": 0, "x": list(range(100))}
    text = orjson.dumps(tricky)
    assert unpack(pack(text)) == text
    not_base64 = {"dtype": "float64", "shape": [1], "base64": "@@@@"}
    text = orjson.dumps({"a": not_base64, "b": [0.5] * 100})
    assert unpack(pack(text)) == text


def test_service_answers_are_stored_compactly_and_read_back_exactly(client, tmp_path):
    store = open_store(None, tmp_path)
    body = star_body(3000)
    for encoding in ("json", "base64"):
        request = orjson.dumps({**body, "encoding": encoding})
        answer = client.post("/v1/formations", content=request,
                             headers={"content-type": "application/json"}).content  # fmt: skip
        packed = pack(answer)
        assert packed.startswith(MAGIC)  # the arrays went binary
        assert len(zlib.compress(packed, 6)) < len(zlib.compress(answer, 6))
        kept_id = store.keep("/v1/formations", request, answer)
        kept = store.kept(kept_id)
        assert kept.answer == answer and kept.body == request
        # a job's answer too
        job, _ = store.submit("/v1/formations", request, time_limit=60.0)
        claimed = store.claim("test")
        assert claimed.id == job.id
        store.finish(job.id, claimed.attempt, status=200, media_type="application/json",
                     answer=answer)  # fmt: skip
        assert store.result(job.id) == (200, "application/json", answer)
        assert store.body(job.id) == request
        decoded = orjson.loads(store.result(job.id)[2])
        assert decoded == orjson.loads(answer)
