# fullcar: the two commands are `make demo` and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test quick bench lint docs dist mutate venv clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[dev]"
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(BIN)/fullcar reproduce --out report --force

test: $(STAMP)
	$(BIN)/python -m pytest -n auto

quick: $(STAMP)
	$(BIN)/python -m pytest -n auto -m quick

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

docs: $(STAMP)
	rm -rf build/docs docs/gallery docs/sg_execution_times.rst
	$(BIN)/sphinx-build -W --keep-going -q -b html docs build/docs
	@echo "the site: build/docs/index.html"

dist: $(STAMP)
	rm -rf dist
	$(BIN)/python -m build --no-isolation --outdir dist .
	$(BIN)/twine check --strict dist/*

mutate: $(STAMP)
	$(BIN)/python -m pip install -q "mutmut>=3.2,<4"
	rm -rf mutants
	$(BIN)/mutmut run || true
	$(BIN)/mutmut results

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks tools examples

clean:
	rm -rf $(VENV) report build dist mutants docs/gallery docs/sg_execution_times.rst *.egg-info
