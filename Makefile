# Fresh machine: `make demo` or `make test`; each builds .venv with pinned dependencies first.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# the demo's offline program (checked like the library)
PROGRAMS := reference/spherecal/programs

.PHONY: demo test lint check bench accuracy repeatability probing-study tcp-study wobj-study install-check clean

$(STAMP): pyproject.toml setup.py constraints.txt
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet -c constraints.txt -e ".[dev]"
	touch $(STAMP)

demo: $(STAMP)
	@echo "The whole calibration in the virtual cell: scCalibrate (rapid/scFlow.mod) calibrates the"
	@echo "probe TCP, corrects the displaced fixture's work object, then the offline program runs."
	$(BIN)/spherecal check rapid $(PROGRAMS)
	$(BIN)/spherecal demo --out out

test: lint check
	$(BIN)/pytest -n 2

lint: $(STAMP)
	$(BIN)/ruff check reference tests benchmarks
	$(BIN)/ruff format --check reference tests benchmarks
	$(BIN)/mypy reference/spherecal

check: $(STAMP)
	$(BIN)/spherecal check rapid robotstudio $(PROGRAMS)
	$(BIN)/spherecal check --robotware 6 rapid/*.mod rapid/rw6/*.mod $(PROGRAMS)

bench: $(STAMP)
	$(BIN)/python benchmarks/interpreter_speed.py
	$(BIN)/python benchmarks/fitsphere_cost.py

accuracy: $(STAMP)
	$(BIN)/python benchmarks/accuracy_study.py

repeatability: $(STAMP)
	$(BIN)/python benchmarks/repeatability_study.py

# ProbeSphere's modes (soft, zero-force, contact): bias to the true centre, spread, cycle time
probing-study: $(STAMP)
	$(BIN)/python benchmarks/probing_study.py

# TCP calibration: ours (cup, sphere), the thesis's method and MToolTCPCalib, 500 repeats each
tcp-study: $(STAMP)
	$(BIN)/python benchmarks/tcp_study.py

# The whole calibration (spherecal demo's flow), 200 runs per series: work-object errors, u95
# coverage, the offline program, and which term limits them
wobj-study: $(STAMP)
	$(BIN)/python benchmarks/wobj_study.py

install-check:
	tools/install_check.sh $(PY)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
