# Two entry points for a fresh machine: `make demo` and `make test`.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test
# Byte-compile what pip installed on every core at once (pip compiles one file after another);
# like pip, it leaves a file that does not compile uncompiled (exit status ignored).
COMPILE = $(BIN)/python -m compileall -q -j 0 $(VENV)/lib > /dev/null || true

.PHONY: env test-env demo test check bench mutate mutate-sample clean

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
	$(BIN)/ruff check spg tests benchmarks tools
	$(BIN)/ruff format --check spg tests benchmarks tools
	$(BIN)/mypy
	$(BIN)/lint-imports

test: test-env
	$(BIN)/python -m pytest -n 2 --dist worksteal

bench: test-env
	$(BIN)/python benchmarks/run_all.py

# Mutation testing (mutmut) of the decision modules listed in tools/mutation.toml, each module's
# mutants against its own tests; prints the kill rate per module (long: run it niced).
mutate: test-env
	nice -n 10 $(BIN)/python tools/mutate.py

# CI's fixed sample (the sample functions of tools/mutation.toml): fails below the kill-rate floor.
mutate-sample: test-env
	$(BIN)/python tools/mutate.py --sample

clean:
	rm -rf $(VENV) runs .pytest_cache
