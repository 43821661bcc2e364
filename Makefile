# Every target creates .venv on first use and installs the project into it.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
HOST ?= 127.0.0.1
PORT ?= 8000
# clients (issue 7): node packages of the TypeScript client, when npm exists
TS_DIR := clients/generated/typescript
NPM := $(shell command -v npm 2>/dev/null)
TS_DEPS := $(if $(NPM),$(TS_DIR)/node_modules/.installed)

.PHONY: serve test lint bench openapi clean clients fuzz load fault

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

serve: $(STAMP)
	$(BIN)/formation-designer serve --host $(HOST) --port $(PORT)

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/mypy

test: $(STAMP) lint $(TS_DEPS)
	$(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py
	$(BIN)/python benchmarks/publish.py

openapi: $(STAMP)
	$(BIN)/python -m service.export_openapi openapi/openapi.json

# -- clients (issue 7): the generated Python and TypeScript clients ---------------
# The TypeScript generator and type checker come from the committed lockfile
# (`npm ci`, no network beyond the npm registry); without npm the TypeScript
# tests skip and say so.
$(TS_DIR)/node_modules/.installed: $(TS_DIR)/package.json $(TS_DIR)/package-lock.json
	cd $(TS_DIR) && npm ci --no-audit --no-fund --loglevel=error
	touch $@

clients: $(STAMP) $(TS_DEPS)
	$(BIN)/python clients/generate.py $(if $(NPM),,--python-only)

# -- reliability (issue 8): live uvicorn on 127.0.0.1, bounded in requests and time --------
# Each prints a Markdown table (also in scripts/results/) and exits non-zero on a failure.
fuzz: $(STAMP)
	$(BIN)/python -m scripts.fuzz

load: $(STAMP)
	$(BIN)/python -m scripts.load

fault: $(STAMP)
	$(BIN)/python -m scripts.fault

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache
