"""Reliability scripts (issue 8): ``make fuzz``, ``make load``, ``make fault``.

Each talks to a real ``uvicorn`` started on a free 127.0.0.1 port
(:mod:`scripts.server`), is bounded in requests and time, prints a Markdown
table, writes it to ``scripts/results/<name>.md`` and exits non-zero when a
check fails.  Run from the repository root: ``python -m scripts.load``.
"""
