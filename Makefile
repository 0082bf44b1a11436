# Two entry points for a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test
# Byte-compile what pip installed on every core at once (pip compiles one file after another);
# like pip, it leaves a file that does not compile uncompiled (exit status ignored).
COMPILE = $(BIN)/python -m compileall -q -j 0 $(VENV)/lib > /dev/null || true

.PHONY: env test-env demo test check bench clean

# What `make demo` needs: spg and its runtime dependencies.
env: $(STAMP)
# What `make test` and `make check` need besides: pytest, selenium, ray, ruff, mypy, import-linter.
test-env: $(TEST_STAMP)

# torch is pinned first: this machine carries a CPU wheel of exactly 2.13.0; any other
# request would pull a multi-GB CUDA build.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet --no-compile torch==2.13.0
	$(BIN)/pip install --quiet --no-compile -e .
	$(COMPILE)
	touch $(STAMP)

$(TEST_STAMP): $(STAMP)
	$(BIN)/pip install --quiet --no-compile -e '.[test,dev]'
	$(COMPILE)
	touch $(TEST_STAMP)

demo: env
	$(BIN)/spg demo

check: test-env
	$(BIN)/ruff check spg tests benchmarks
	$(BIN)/ruff format --check spg tests benchmarks
	$(BIN)/mypy
	$(BIN)/lint-imports

test: test-env
	$(BIN)/python -m pytest -n 2 --dist worksteal

bench: test-env
	$(BIN)/python benchmarks/run_all.py

clean:
	rm -rf $(VENV) runs .pytest_cache
