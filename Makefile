# Two entry points: `make demo` (reproduce the paper's figures and write the report) and
# `make test` (lint, the type checker and the test suite). Both set up the virtual environment
# first.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
OUT ?= out
# PyTorch for PPO (the rl extra): a CPU build, installed before the extras so that they take it.
TORCH ?= torch==2.13.0

.PHONY: setup demo test lint format clean

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet '$(TORCH)'
	$(BIN)/pip install --quiet -e '.[dev]'
	$(BIN)/huntgather compile
	touch $@

setup: $(BIN)/.installed

demo: setup
	$(BIN)/huntgather compile
	MPLBACKEND=Agg $(BIN)/huntgather reproduce all --out $(OUT)

test: setup
	$(BIN)/ruff check src tests
	$(BIN)/ruff format --check src tests
	$(BIN)/mypy
	MPLBACKEND=Agg SDL_VIDEODRIVER=dummy $(BIN)/pytest

lint: setup
	$(BIN)/ruff check src tests
	$(BIN)/mypy

format: setup
	$(BIN)/ruff format src tests
	$(BIN)/ruff check --fix src tests

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .ruff_cache .mypy_cache .hypothesis
