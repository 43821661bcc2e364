"""service.wire: every decoding error says what was wrong; encodings round-trip exactly."""

from __future__ import annotations

import numpy as np
import orjson
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from service import serialise, wire

from .helpers import as_binary, decode

ERRORS = [
    ("scalar-bool", lambda: wire.decode_array(True, "x"), "got a boolean"),
    ("object-for-number", lambda: wire.decode_real({"a": 1}, "x"), "got an object"),
    ("wrong-type", lambda: wire.decode_array("1.5", "x"), "got str"),
    ("complex-binary-as-real", lambda: wire.decode_real(as_binary([1j]), "x"), "complex128"),
    ("missing-re", lambda: wire.decode_array({"im": [1]}, "x"), "needs 're'"),
    (
        "binary-without-text",
        lambda: wire.decode_array({"dtype": "float64", "shape": [1], "base64": 5}, "x"),
        "'base64' string",
    ),
    (
        "binary-shape-3d",
        lambda: wire.decode_array({"dtype": "float64", "shape": [1, 1, 1], "base64": ""}, "x"),
        "at most 2",
    ),
    ("coo-here", lambda: wire.decode_array({"format": "coo"}, "x"), "not accepted here"),
    (
        "unknown-format",
        lambda: wire.decode_array({"format": "csc", "re": [1]}, "x"),
        "unknown format",
    ),
    ("non-integer-index", lambda: wire.decode_index_array([0.5], "x"), "must be integers"),
    ("negative-index", lambda: wire.decode_index_array([-1], "x"), "non-negative"),
    ("index-matrix", lambda: wire.decode_index_array([[1]], "x"), "1-D array of indices"),
    (
        "coo-bad-shape",
        lambda: wire.decode_sparse({"shape": [0, 2]}, "x", max_size=9),
        "two positive",
    ),
    (
        "coo-missing-row",
        lambda: wire.decode_sparse({"shape": [2, 2]}, "x", max_size=9),
        "needs 'row'",
    ),
    (
        "coo-over-the-limit",
        lambda: wire.decode_sparse({"shape": [10, 2]}, "x", max_size=9, limit="dense"),
        r"coo shape \[10, 2\] exceeds the dense limit of 9 agents",
    ),
    (
        "coo-over-int32-whatever-the-limit",
        lambda: wire.decode_sparse({"shape": [2**31, 1]}, "x", max_size=2**40),
        f"limit of {2**31 - 1} agents",
    ),
    (
        "coo-more-entries-than-cells",
        lambda: wire.decode_sparse(
            {"shape": [1, 2], "row": [0, 0, 0], "col": [0, 1, 1], "re": [1, 2, 3]}, "x", max_size=9
        ),
        "3 coo entries for a 1×2 matrix",
    ),
    ("bool-among-ints", lambda: wire.decode_array([0, True, -2], "x"), "boolean entry"),
    ("bool-among-floats", lambda: wire.decode_real([0.5, False], "x"), "boolean entry"),
    ("bool-in-a-row", lambda: wire.decode_array([[1, 2], [3, True]], "x"), "boolean entry"),
    ("bool-index", lambda: wire.decode_index_array([0, True], "x"), "boolean entry"),
    ("not-a-vector", lambda: wire.decode_array([[1, 2]], "x", ndim=1), "vector"),
    ("not-a-number", lambda: wire.decode_array([1, 2], "x", ndim=0), "a number"),
    (
        "dense-too-large",
        lambda: wire.encode_matrix(sp.eye_array(3, format="csr"), output="dense", max_dense=2),
        "dense limit",
    ),
]


@pytest.mark.parametrize(("call", "words"), [e[1:] for e in ERRORS], ids=[e[0] for e in ERRORS])
def test_wire_errors_say_what_was_wrong(call, words):
    with pytest.raises(wire.WireError, match=words):
        call()


def test_sparse_input_sums_duplicates_and_keeps_im_optional():
    m = wire.decode_matrix(
        {"format": "coo", "shape": [2, 3], "row": [0, 0, 1], "col": [2, 2, 0], "re": [1, 2, 5]},
        "m",
        max_size=3,
    )
    np.testing.assert_array_equal(m.toarray(), [[0, 0, 3], [5, 0, 0]])
    assert not np.iscomplexobj(m.toarray())


def test_zero_imaginary_part_gives_a_real_array():
    arr = wire.decode_array({"re": [1.0, 2.0], "im": [0, 0]}, "x")
    assert arr.dtype == np.float64


def _roundtrip(document):
    return orjson.loads(wire.dumps(document))


matrices = hnp.arrays(
    np.complex128,
    st.tuples(st.integers(1, 6), st.integers(1, 6)),
    elements=st.complex_numbers(max_magnitude=1e6, allow_nan=False, allow_infinity=False),
)


@settings(max_examples=40)
@given(matrices, st.sampled_from(["json", "base64"]), st.sampled_from(["dense", "sparse"]))
def test_matrix_encodings_round_trip_exactly(M, encoding, output):
    back = decode(_roundtrip(wire.encode_matrix(M, output=output, encoding=encoding)))
    np.testing.assert_array_equal(back, M)
    again = wire.decode_matrix(
        _roundtrip(wire.encode_matrix(M, output=output, encoding=encoding)), "m", max_size=6
    )
    np.testing.assert_array_equal(again.toarray() if sp.issparse(again) else again, M)


def test_large_arrays_are_written_in_blocks_and_read_back():
    rng = np.random.default_rng(3)
    big = rng.standard_normal((300, 400)) + 1j * rng.standard_normal((300, 400))
    encoded = wire.encode_complex(big)
    assert isinstance(encoded["re"], wire.RawParts)  # pieces, never one huge copy
    np.testing.assert_array_equal(decode(_roundtrip(encoded)), big)


def test_edge_objects_match_a_plain_encoding():
    sources = np.arange(120_000) % 7
    targets = np.arange(120_000) % 11
    weights = sources * 0.5 + 1j * targets
    raw = b"".join(wire.to_chunks({"e": wire._edge_objects(sources, targets, weights)}))
    plain = [
        {"source": int(s), "target": int(t), "weight": {"re": float(w.real), "im": float(w.imag)}}
        for s, t, w in zip(sources, targets, weights, strict=True)
    ]
    assert orjson.loads(raw) == {"e": plain}
    assert (
        orjson.loads(b"".join(wire.to_chunks(wire._edge_objects(sources[:0], targets[:0], None))))
        == []
    )


def _written_both_ways(encode):
    """The text of ``encode()`` as written (small arrays and edge lists left to orjson's one
    call) and with every array and edge list pre-serialised (the path of large answers)."""
    direct = wire.dumps(encode())
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(serialise, "SMALL_ARRAY", 0)
        mp.setattr(wire, "_SMALL_EDGES", 0)
        serialised = wire.dumps(encode())
    return direct, serialised


edge_numbers = st.floats(allow_nan=False, allow_infinity=False) | st.sampled_from(
    [0.0, -0.0, 5e-324, 1e-7, 1e16, 1e17, 0.1, 2.2250738585072014e-308]
)


@settings(max_examples=40)
@given(matrices, st.sampled_from(["dense", "sparse"]))
def test_small_arrays_are_written_as_their_pre_serialised_text(M, output):
    """Leaving small arrays to orjson changes no byte of an answer."""
    real = np.ascontiguousarray(M.real)
    forms = [M, real, sp.csr_array(M), sp.csr_matrix(real), sp.csr_array(np.round(real))]
    forms.append(sp.csr_array(np.round(real).astype(np.int64)))
    for matrix in forms:
        direct, serialised = _written_both_ways(
            lambda m=matrix: wire.encode_matrix(m, output=output)
        )
        assert direct == serialised
    for encode in (lambda: wire.encode_complex(real), lambda: wire.encode_index(np.arange(7))):
        direct, serialised = _written_both_ways(encode)
        assert direct == serialised


@settings(max_examples=40)
@given(st.lists(st.tuples(st.integers(0, 2**40), st.integers(0, 9), edge_numbers, edge_numbers)))
def test_short_edge_lists_are_written_as_their_pre_serialised_text(edges):
    sources = np.array([e[0] for e in edges], dtype=np.int64)
    targets = np.array([e[1] for e in edges], dtype=np.int64)
    weights = np.array([complex(e[2], e[3]) for e in edges], dtype=np.complex128)
    for w in (weights, None):
        direct, serialised = _written_both_ways(
            lambda w=w: {"e": wire._edge_objects(sources, targets, w)}
        )
        assert direct == serialised


def _outcome(fn):
    try:
        return ("ok", fn().tolist())
    except wire.WireError as err:
        return ("error", str(err))


magnitudes = st.floats(allow_nan=False, allow_infinity=False) | st.sampled_from(
    [1e150, -1e150, 1.0000000000000002e150, -1.1e150, 1e308, 0.0, -0.0]
)


@settings(max_examples=60)
@given(st.lists(magnitudes | st.integers(-(2**62), 2**62), min_size=1, max_size=40))
def test_the_short_list_magnitude_check_agrees_with_numpy(values):
    """A flat list up to 32 numbers is checked entry by entry, longer ones by numpy: the same
    verdict and message either way (the message names the first bad index)."""
    short = _outcome(lambda: wire.decode_real(values, "x"))
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(wire, "_SHORT_LIST", -1)
        by_numpy = _outcome(lambda: wire.decode_real(values, "x"))
    assert short == by_numpy
    assert (short[0] == "ok") == all(abs(v) <= wire.MAX_MAGNITUDE for v in values)


def _decoded(fn):
    try:
        arr = fn()
        return ("ok", arr.dtype.str, arr.shape, arr.tobytes())  # bit for bit: -0.0 stays
    except wire.WireError as err:
        return ("error", str(err))


entries = (
    magnitudes
    | st.sampled_from([float("nan"), float("inf"), -float("inf"), True, False, 1, 0, 10**400])
    | st.integers(-(2**62), 2**62)
)


@settings(max_examples=80)
@given(
    st.lists(entries, min_size=0, max_size=40)
    | st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=1, max_size=33),
    st.sampled_from(["array", "real", "pair"]),
)
def test_short_float_lists_decode_as_the_general_path(values, form):
    """A short list of plain floats skips numpy's checks (:func:`wire._short_floats`): the same
    array, bit for bit, or the same error as the general path, whatever the list holds."""

    def decode_it():
        if form == "array":
            return wire.decode_array(values, "x", ndim=1)
        if form == "real":
            return wire.decode_real(values, "x", ndim=1)
        return wire.decode_array({"re": values, "im": values[::-1]}, "x", ndim=1)

    fast = _decoded(decode_it)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(wire, "_short_floats", lambda value: False)
        general = _decoded(decode_it)
    assert fast == general


def test_numbers_equal_to_one_and_zero_are_not_booleans():
    """The boolean check looks at types, not values: 1, 0, 1.0 and 0.0 are numbers."""
    np.testing.assert_array_equal(wire.decode_array([1, 0, 1.0, 0.0], "x"), [1, 0, 1, 0])
    np.testing.assert_array_equal(wire.decode_array([[1, 0], [0, 1]], "x"), np.eye(2))
    # pre-decoded arrays (the decoder process, the binary form) skip the list check
    big = np.arange(10**5, dtype=np.float64) % 2
    np.testing.assert_array_equal(wire.decode_real(big, "x"), big)


def test_a_boolean_is_found_anywhere_in_a_long_nested_list():
    rows = np.zeros((300, 300)).tolist()
    for i, j in ((0, 0), (299, 299), (150, 7)):
        bad = [list(r) for r in rows]
        bad[i][j] = False
        with pytest.raises(wire.WireError, match=r"x: expected numbers, got a boolean entry"):
            wire.decode_array(bad, "x")
    assert wire.decode_array(rows, "x").shape == (300, 300)
