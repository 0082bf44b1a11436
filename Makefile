# Two entry points for a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: env demo test check bench clean

env: $(STAMP)

# torch is pinned first: this machine carries a CPU wheel of exactly 2.13.0; any other
# request would pull a multi-GB CUDA build.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -e '.[test,dev]'
	touch $(STAMP)

demo: env
	$(BIN)/spg demo

check: env
	$(BIN)/ruff check spg tests benchmarks
	$(BIN)/ruff format --check spg tests benchmarks
	$(BIN)/mypy

test: env
	$(BIN)/python -m pytest -n 2 --dist worksteal

bench: env
	$(BIN)/python benchmarks/run_all.py

clean:
	rm -rf $(VENV) runs .pytest_cache
