# pfsph: `make demo` runs the demo, `make test` the test suite; both set up
# everything (virtual environment, LAMMPS wheel, plugin build) on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.pfsph-installed
SOURCES := CMakeLists.txt pyproject.toml $(wildcard lammps-package/*.cpp lammps-package/*.h python/pfsph/*.py python/pfsph/*/*.py inputs/*.lmp)

# The locked Python environment (requirements/README.md): one lock per Python that it holds for,
# Debian 12's 3.11 and Debian 13's 3.13, with the hash of every file; `make lock` makes them anew.
LOCK_PYTHONS := 3.11 3.13
PYVER     := $(shell $(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null)
LOCK      := requirements/lock-py$(PYVER).txt
BOOTSTRAP := requirements/bootstrap-py$(PYVER).txt
PIP_INSTALL := $(PY) -m pip install --quiet --disable-pip-version-check
UV_VERSION := 0.13.8
UV        := build/uv/bin/uv

.PHONY: all install demo test check stress bench campaign figures clean lock lammps-openmpi test-openmpi test-openmpi-2021

all: install

$(VENV)/bin/python:
	@[ -n "$(PYVER)" ] || { echo "pfsph: cannot run PYTHON='$(PYTHON)': name a Python 3.11 or 3.13, e.g. make PYTHON=python3.11" >&2; exit 1; }
	@[ -f "$(LOCK)" ] || { echo "pfsph: no lock for Python '$(PYVER)' ($(PYTHON)): requirements/ holds $(LOCK_PYTHONS); run make PYTHON=python3.11 (or python3.13), or add the version to LOCK_PYTHONS and run make lock" >&2; exit 1; }
	$(PYTHON) -m venv $(VENV)

# 1. pip, setuptools and wheel of the lock; 2. the whole lock, its source archives built in .venv
# by those (--no-build-isolation), every file checked against its hash; 3. pfsph itself, built
# against the lock's LAMMPS wheel, fetching nothing more (--no-deps); 4. pip check.
$(STAMP): $(VENV)/bin/python $(LOCK) $(BOOTSTRAP) $(SOURCES)
	$(PIP_INSTALL) --require-hashes -r $(BOOTSTRAP)
	$(PIP_INSTALL) --require-hashes --no-build-isolation -r $(LOCK)
	$(PIP_INSTALL) --no-build-isolation --no-deps .
	$(PY) -m pip check
	touch $(STAMP)

# Regenerate the locks from pyproject.toml (dependencies, extras test and campaign) and
# requirements/build.in (the build requirements and the installers), with uv's resolver.
$(UV):
	$(PYTHON) -m venv build/uv
	build/uv/bin/python -m pip install --quiet --disable-pip-version-check "uv==$(UV_VERSION)"

UV_COMPILE = $(UV) pip compile --quiet --generate-hashes --python-version $$v --python-platform linux

lock: $(UV)
	for v in $(LOCK_PYTHONS); do \
	  $(UV_COMPILE) --custom-compile-command "make lock  (Python $$v, Linux)" \
	    --extra test --extra campaign pyproject.toml requirements/build.in -o requirements/lock-py$$v.txt && \
	  $(UV_COMPILE) --custom-compile-command "make lock  (Python $$v, Linux: the installers of lock-py$$v.txt)" \
	    -c requirements/lock-py$$v.txt requirements/bootstrap.in -o requirements/bootstrap-py$$v.txt || exit 1; \
	done

install: $(STAMP)

demo: install
	$(VENV)/bin/pfsph demo

test: install
	$(PY) -m pytest -q --durations=25 tests

# the edit loop: every test not marked slow (docs/testing.md)
check: install
	$(PY) -m pytest -q -m "not slow" --durations=10 tests

# SIGTERM at 20 moments of the smoke campaign, each within 0.5 s of a job's end (make test runs 3)
stress: install
	PFSPH_SIGTERM_TRIALS=20 $(PY) -m pytest -q -s tests/campaigns/test_campaign_signals.py

bench: install
	$(VENV)/bin/pfsph bench

# the section-4 campaigns on Snakemake: make campaign SIZE=laptop (smoke | laptop | paper; ARGS=-n: dry run)
SIZE ?= smoke
campaign: install
	$(VENV)/bin/pfsph campaign inclined $(SIZE) $(ARGS)

# the speed-against-accuracy charts and results/convergence/summary.csv, redrawn from the committed
# results/*.csv alone (runs nothing; docs/convergence.md)
figures: install
	$(VENV)/bin/pfsph plot convergence
	$(PY) -m pfsph.calibration figures stability-map laptop

# LAMMPS from Debian's source package built with Open MPI (cached in
# /var/cache/pfsph by version), pfsph as its plugin and compiled into it.
# PFSPH_LAMMPS: 2025 (LAMMPS 4 Feb 2025, Debian 13's source), 2021 (29 Sep 2021,
# Debian 12's) or both, e.g. make lammps-openmpi PFSPH_LAMMPS="2025 2021"
PFSPH_LAMMPS ?= 2025
lammps-openmpi:
	PFSPH_LAMMPS="$(PFSPH_LAMMPS)" cluster/build-lammps-openmpi.sh all

# core tests, the /omp styles' tests and the plugin version check against the
# plugin and in-tree Open MPI builds of PFSPH_LAMMPS; the 2021 sources compiled
# -fsyntax-only when 2021 itself is not tested (CI: make test-openmpi)
test-openmpi: install
	PFSPH_LAMMPS="$(PFSPH_LAMMPS)" cluster/test-openmpi.sh

# the same against LAMMPS 29 Sep 2021 (opt-in, not in CI: docs/cluster.md, CI)
test-openmpi-2021: install
	PFSPH_LAMMPS=2021 cluster/test-openmpi.sh

clean:
	rm -rf build $(VENV) .pytest_cache
