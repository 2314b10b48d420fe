# Two commands on a fresh machine (each creates the virtual environment it needs):
#   make demo   runs the thesis experiments and their stability checks and writes results/
#               (open results/index.html)
#   make test   runs the linter and the test suite (installs headless Chromium for the
#               report's browser test when it is missing: Debian packages, needs root or sudo)
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: demo test clean browser

$(VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $@

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

demo: $(VENV)/.installed
	@names=$$($(BIN)/lfd-drake list | cut -d' ' -f1); set -- $$names; i=0; start=$$(date +%s); \
	for name in $$names; do \
	  i=$$((i + 1)); \
	  echo "== experiment $$i of $$#: $$name, run ($$(( $$(date +%s) - start )) s elapsed)" >&2; \
	  $(BIN)/lfd-drake run diagrams/$$name.yaml --out results/$$name --meshcat || exit $$?; \
	  echo "== experiment $$i of $$#: $$name, stability check ($$(( $$(date +%s) - start )) s elapsed)" >&2; \
	  $(BIN)/lfd-drake check diagrams/$$name.yaml --out results/$$name || exit $$?; \
	done; \
	echo "== report ($$(( $$(date +%s) - start )) s elapsed)" >&2; \
	$(BIN)/lfd-drake report results || exit $$?; \
	echo "== make demo done in $$(( $$(date +%s) - start )) s: open results/index.html" >&2

browser:
	command -v chromium >/dev/null && command -v chromedriver >/dev/null || { \
	  $(SUDO) apt-get update -q && \
	  $(SUDO) apt-get install -y -q --no-install-recommends chromium chromium-driver; }

# The suite runs on one worker per core (at most 4), each test file on one worker so that its
# module-scoped fixtures run once, with one BLAS thread per worker so that workers do not
# compete for the cores.
test: $(VENV)/.installed browser
	$(BIN)/ruff check .
	OMP_NUM_THREADS=1 $(BIN)/python -m pytest -n auto --maxprocesses 4 --dist loadfile --durations=10

clean:
	rm -rf $(VENV) results
