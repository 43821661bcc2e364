"""Requests the document accepts are refused only for the rules it cannot state (issue 18).

Schemathesis generates schema-valid bodies (positive mode) for every ``POST``
operation and checks them with ``positive_data_acceptance``.  A body the
document allows may still be refused for a rule JSON Schema cannot express
(two fields that must agree, rows of equal length, a deployment limit, the
paper's conditions on the numbers): each such refusal must be one of
:data:`RULES`, and each rule is listed in docs/service.md under "Rules beyond
the schema".  A refusal that matches none is a rule the document should state
(or a bug): the test prints it.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import schemathesis
from schemathesis.specs.openapi.checks import positive_data_acceptance

from service.main import create_app
from service.settings import Settings

ROOT = Path(__file__).resolve().parents[2]

#: the rules beyond the schema: (name in docs/service.md, what a refusal of it says)
RULES: list[tuple[str, str]] = [
    ("rectangular rows", r"not a rectangular array of numbers"),
    ("re and im of one shape", r"'re' has shape .* but 'im' has shape"),
    ("binary length", r"needs \d+ bytes|decoded \d+ bytes|invalid base64"),
    ("binary dtype", r"expected real numbers, got complex128|indices must be integers"),
    (
        "coo entries",
        r"coo 'row', 'col'|coo index out of range|coo entries for a|is not below 2\*\*63",
    ),
    ("deployment limits", r"exceeds the \w+ limit|limit_exceeded|at most \d+ agents"),
    (
        "sizes agree",
        r"must have \d+ (entries|rows|columns)|must have \d+ or \d+ columns|must be square"
        r"|must be n×[mn]|one entry per agent|must list|needs at least|must be a list of"
        r"|got shape|must be \d+ distinct|one of each per agent",
    ),
    ("every agent actuated", r"is zero at agent|zero entries at|Ker B"),
    ("independent eigenvectors", r"singular or ill-conditioned"),
    ("nonzero where the paper needs it", r"zero vector|is zero;|nonzero angular rate"),
    (
        "fields that go together",
        r"needs \w+ \(|only with|only for|needs the|does not apply to|applies to",
    ),
    ("a study's design", r"did not make a Problem 1"),
    (
        "one of two fields",
        r"not both|give count|homogeneous team|are not indices of models|or design_id\.",
    ),
]

#: generated bodies per operation (positive mode only)
EXAMPLES_PER_OPERATION = 25

CONFIG = schemathesis.Config.from_dict(
    {
        "seed": 18,
        "generation": {
            "mode": "positive",
            "max-examples": EXAMPLES_PER_OPERATION,
            "deterministic": True,
            "database": "none",
        },
        "phases": {"coverage": {"enabled": False}, "stateful": {"enabled": False}},
    }
)
APP = create_app(Settings(convex_time_limit=2.0))
schema = schemathesis.openapi.from_asgi("/openapi.json", APP, config=CONFIG).include(
    method="POST"
)


def _messages(response) -> list[str]:
    """What a refusal says: each validation message, or the problem's detail."""
    body = response.json()
    detail = body.get("detail")
    if isinstance(detail, list):
        return [str(d.get("msg", "")) for d in detail]
    return [str(detail)]


def unlisted(messages: list[str]) -> list[str]:
    """The messages no rule of :data:`RULES` explains."""
    return [m for m in messages if not any(re.search(p, m) for _, p in RULES)]


@schema.parametrize()
def test_schema_valid_requests_are_refused_only_for_listed_rules(case):
    response = case.call()
    try:
        case.validate_response(response, checks=[positive_data_acceptance])
    except BaseExceptionGroup:  # schemathesis' failures: the body was valid and refused
        left = unlisted(_messages(response))
        assert not left, (
            f"{case.path}: a schema-valid body was refused for a rule docs/service.md does not "
            f"list (state it in the schema, or add it to the rules): {left}"
        )


def test_every_rule_is_in_the_docs():
    text = (ROOT / "docs" / "service.md").read_text()
    section = text.split("## Rules beyond the schema", 1)
    assert len(section) == 2, "docs/service.md has no 'Rules beyond the schema' section"
    missing = [name for name, _ in RULES if f"**{name}**" not in section[1]]
    assert not missing, missing


@pytest.mark.parametrize(
    "message",
    [
        "A: not a rectangular array of numbers: row 0 has 2 entries but row 1 has 1",
        "b is zero at agent(s) [0]: those agents have no input.",
    ],
)
def test_the_rules_recognise_their_refusals(message):
    assert not unlisted([message])


def test_an_unlisted_refusal_is_reported():
    assert unlisted(["body.samples: Input should be a valid integer"])
