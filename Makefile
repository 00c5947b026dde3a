# jumpgen: `make run` (the paper's experiment) and `make test` (lint, types, tests).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
OUT ?= results
export MUJOCO_GL ?= egl

.PHONY: install run test lint bench clean

$(BIN)/jumpgen: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $@

install: $(BIN)/jumpgen

run: install
	$(BIN)/jumpgen reproduce --out $(OUT)

lint: install
	$(BIN)/ruff check src tests benchmarks scripts
	$(BIN)/ruff format --check src tests benchmarks scripts
	$(BIN)/mypy

test: lint
	$(BIN)/pytest -q -n 2 --dist loadgroup --no-loadscope-reorder --durations=15

bench: install
	$(BIN)/pip install --quiet -e '.[bench]'
	$(BIN)/python benchmarks/bench_wholebody.py --json
	$(BIN)/python benchmarks/bench_dynamic.py --json
	$(BIN)/python benchmarks/bench_sweep.py --json
	$(BIN)/python benchmarks/bench_sim.py --json

clean:
	rm -rf $(VENV) .mypy_cache .ruff_cache .pytest_cache
