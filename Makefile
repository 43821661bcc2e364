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
# the page at / (issue 16): esbuild and axe-core for web/, when npm exists
WEB_DEPS := $(if $(NPM),web/node_modules/.installed)

# the lock (issue 19): every package of .venv, pinned with hashes (runtime, the dev extra and
# the build backend of the editable install); pyproject.toml keeps the ranges
LOCK := requirements/dev.lock
PROJECT := $(VENV)/.project
# pip-tools lives in a venv of its own, so .venv holds the locked set and nothing else
LOCK_VENV := .venv-lock
PIP_TOOLS := pip-tools==7.7.0
# --no-emit-index-url/--no-emit-find-links: no index or folder of the compiling machine goes
# into the lock (pip's own configuration chooses where to download from); --allow-unsafe pins
# setuptools too; --no-strip-extras keeps uvicorn[standard] visible; --build-deps-for editable
# adds hatchling and what it needs, so `pip install -e .` builds with no download
LOCK_FLAGS := --quiet --generate-hashes --allow-unsafe --no-strip-extras --extra dev \
	--build-deps-for editable --no-emit-index-url --no-emit-find-links --no-emit-trusted-host \
	$(if $(UPGRADE),--upgrade)

.PHONY: serve test lint bench openapi clean clients fuzz load fault lock web

# .venv is made anew whenever the lock changes, so it holds exactly the locked files:
# pip alone, hashes required, nothing resolved at install time
$(STAMP): $(LOCK)
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps -r $(LOCK)
	touch $(STAMP)

# the project itself, editable, built by the locked hatchling
$(PROJECT): $(STAMP) pyproject.toml
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $(PROJECT)

# `make lock` after changing pyproject.toml's dependencies: keeps every pin it can, adds what
# is new; `make lock UPGRADE=1` moves every pin to the newest release the ranges allow
lock: $(LOCK_VENV)/.installed
	CUSTOM_COMPILE_COMMAND="make lock" $(LOCK_VENV)/bin/pip-compile $(LOCK_FLAGS) \
		--output-file $(LOCK) pyproject.toml
	$(LOCK_VENV)/bin/python scripts/lock.py stamp

$(LOCK_VENV)/.installed:
	$(PYTHON) -m venv $(LOCK_VENV)
	$(LOCK_VENV)/bin/python -m pip install --quiet $(PIP_TOOLS)
	touch $@

serve: $(PROJECT)
	$(BIN)/formation-designer serve --host $(HOST) --port $(PORT)

lint: $(PROJECT)
	$(BIN)/ruff check .
	$(BIN)/mypy

test: $(PROJECT) lint $(TS_DEPS) $(WEB_DEPS)
	$(BIN)/python -m pytest

bench: $(PROJECT)
	$(BIN)/python benchmarks/run_all.py
	$(BIN)/python benchmarks/publish.py

openapi: $(PROJECT)
	$(BIN)/python -m service.export_openapi openapi/openapi.json

# -- clients (issue 7): the generated Python and TypeScript clients ---------------
# The TypeScript generator and type checker come from the committed lockfile
# (`npm ci`, no network beyond the npm registry); without npm the TypeScript
# tests skip and say so.
$(TS_DIR)/node_modules/.installed: $(TS_DIR)/package.json $(TS_DIR)/package-lock.json
	cd $(TS_DIR) && npm ci --no-audit --no-fund --loglevel=error
	touch $@

clients: $(PROJECT) $(TS_DEPS)
	$(BIN)/python clients/generate.py $(if $(NPM),,--python-only)

# -- the page (issue 16): web/src built into service/static/web (committed; `make serve`
# needs no node). tests/web/test_build.py rebuilds it and fails on drift when npm exists.
web/node_modules/.installed: web/package.json web/package-lock.json
	cd web && npm ci --no-audit --no-fund --loglevel=error
	touch $@

web: $(TS_DEPS) $(WEB_DEPS)
	cd web && node_modules/.bin/tsc --noEmit -p tsconfig.json && node build.mjs

# -- reliability (issue 8): live uvicorn on 127.0.0.1, bounded in requests and time --------
# Each prints a Markdown table (also in scripts/results/) and exits non-zero on a failure.
fuzz: $(PROJECT)
	$(BIN)/python -m scripts.fuzz

load: $(PROJECT)
	$(BIN)/python -m scripts.load

# and the server's memory after 20 large requests, synchronous and as jobs (docs/jobs.md)
fault: $(PROJECT)
	$(BIN)/python -m scripts.fault
	$(BIN)/python -m scripts.jobs_memory

clean:
	rm -rf $(VENV) $(LOCK_VENV) .pytest_cache .mypy_cache .ruff_cache
