# Two commands on a fresh machine (each creates the virtual environment it needs):
#   make demo   runs the thesis experiments that exist so far and writes results/
#   make test   runs the linter and the test suite
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: demo test clean

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $@

demo: $(VENV)/.installed
	$(BIN)/lfd-drake run diagrams/ch3_pick_and_place.yaml --out results/ch3_pick_and_place
	$(BIN)/lfd-drake run diagrams/ch4_tnvic_gaps.yaml --out results/ch4_tnvic_gaps
	$(BIN)/lfd-drake run diagrams/ch5_exp1_reaching.yaml --out results/ch5_exp1_reaching
	$(BIN)/lfd-drake run diagrams/ch5_exp2_wire_loop.yaml --out results/ch5_exp2_wire_loop
	$(BIN)/lfd-drake run diagrams/ch5_exp3_tens.yaml --out results/ch5_exp3_tens

test: $(VENV)/.installed
	$(BIN)/ruff check .
	$(BIN)/python -m pytest

clean:
	rm -rf $(VENV) results
