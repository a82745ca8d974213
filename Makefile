# DroneGo: `make run` runs the workflow, `make test` lints and runs every test,
# `make test-fast` lints and runs the unit tests only (no end-to-end run, no test that reads the
# whole Puerto Rico data),
# `make test-cluster` runs the test config on a local one-node SLURM cluster (as root on
# Debian: tools/slurm/). Each creates .venv from environment.lock when it is missing.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# The one lint finding we accept: every rule runs in the single pinned environment
# (environment.lock) rather than a per-rule conda environment or container.
ALLOWED_LINT := Specify a conda environment or container for each rule

.PHONY: install run reproduce test test-fast test-cluster lint pytest pytest-fast lock clean

$(STAMP): environment.lock pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r environment.lock
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

# The pinned environment alone (.venv), e.g. on a cluster's login node before a profile run.
install: $(STAMP)

run: $(STAMP)
	$(BIN)/snakemake --cores all

# The reproducible run (config/reproduce.yaml: iteration limits, 72 h campaign) in runs/reproduce,
# then the figures the docs publish: docs/results.json, docs/results.md and README's headline
# table (python -m dronego.published; tests/test_published.py checks that they agree).
REPRODUCE := runs/reproduce
reproduce: $(STAMP)
	$(BIN)/snakemake --cores all --configfile config/reproduce.yaml --directory $(REPRODUCE)
	$(BIN)/python -m dronego.published --results $(REPRODUCE)/results

test: lint pytest

# Under 2 minutes: the tests marked neither e2e nor mirror (pyproject.toml, tests/conftest.py).
test-fast: lint pytest-fast

# Starts the cluster, runs tests/test_cluster.py (local run and profiles/slurm run of
# config/test.yaml, compared) and stops the cluster, also when a test fails.
test-cluster: $(STAMP)
	PYTHON=$(BIN)/python bash tools/slurm/test-cluster.sh

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	@$(BIN)/snakemake --lint > .snakemake-lint.log 2>&1; \
	if ! grep -qE '^(Lints for|Congratulations)' .snakemake-lint.log; then \
	  cat .snakemake-lint.log; echo "snakemake --lint did not run"; exit 1; fi; \
	findings=$$(grep -E '^    \* ' .snakemake-lint.log | grep -vF '$(ALLOWED_LINT)'); \
	if [ -n "$$findings" ]; then cat .snakemake-lint.log; \
	  echo "snakemake --lint findings:"; echo "$$findings"; exit 1; fi; \
	echo "snakemake --lint: no finding other than '$(ALLOWED_LINT)'"

# The 15 slowest tests are listed at the end, so that a CI log shows where its time went.
pytest: $(STAMP)
	$(BIN)/python -m pytest --durations=15

pytest-fast: $(STAMP)
	$(BIN)/python -m pytest -m "not e2e and not mirror"

# Re-resolve every dependency of requirements.in, pinned with hashes, into environment.lock
# (Python 3.11, Linux x86_64). Uses uv in a throw-away virtual environment. Then pins
# urllib3[socks] beside urllib3 (same version and hashes): pip's hash-checking install of a
# fresh venv needs both, because selenium asks for the extra (tools/pin_extras.py).
lock:
	$(PYTHON) -m venv .venv-lock
	.venv-lock/bin/python -m pip install --quiet uv==0.13.14
	.venv-lock/bin/uv pip compile requirements.in --python-version 3.11 \
	  --python-platform x86_64-manylinux_2_28 --generate-hashes -o environment.lock
	$(PYTHON) tools/pin_extras.py environment.lock 'urllib3[socks]'
	rm -rf .venv-lock

clean:
	rm -rf results resources logs .snakemake .snakemake-lint.log
