# The README's commands. Each target creates .venv when it is missing and
# installs the package (building the Rust extension) before it runs.
PYTHON  ?= python3
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.sdps-installed
SOURCES := $(shell find crates python -name '*.rs' -o -name '*.py' -o -name 'Cargo.toml' 2>/dev/null) Cargo.toml pyproject.toml

.PHONY: demo test test-rust test-python validate bench lint install clean

demo: $(STAMP)
	$(VENV)/bin/sdps run examples/validation-vehicle.toml -o out/validation-vehicle --plots
	$(VENV)/bin/sdps run examples/validation-vehicle-parachute.toml -o out/validation-vehicle-parachute --plots
	$(PY) scripts/parachute_cd_sweep.py -o out/parachute-cd-sweep

test: test-rust test-python

test-rust:
	cargo test -p sdps-core

# Two workers, each test file on one of them (a file's module fixtures are computed once).
test-python: $(STAMP)
	$(PY) -m pytest -q -n 2 --dist loadfile

# The verification and validation suite (docs/validation/README.md); `make test` runs its --quick set.
validate: $(STAMP)
	$(VENV)/bin/sdps validate -o out/validate

# Criterion (the Rust core), then scripts/bench.py through the Python API beside
# RocketPy 1.13 (installed by the script in out/bench/rocketpy-venv): a table and out/bench/bench.json.
bench: $(STAMP)
	cargo bench -p sdps-core
	$(PY) scripts/bench.py --dask

lint:
	cargo fmt --all -- --check
	cargo clippy -p sdps-core -p sdps-py -- -D warnings

install: $(STAMP)

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

# Build dependencies are installed once into the venv, then the package is
# built without isolation so that cargo's incremental cache is reused.
$(STAMP): $(PY) $(SOURCES)
	$(PY) -m pip install --quiet "maturin>=1.7,<2"
	PATH="$(abspath $(VENV))/bin:$$PATH" $(PY) -m pip install --quiet --no-build-isolation -e ".[test]"
	touch $(STAMP)

clean:
	rm -rf $(VENV) target
