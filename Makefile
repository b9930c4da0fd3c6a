# pfsph: `make demo` runs the demo, `make test` the test suite; both set up
# everything (virtual environment, LAMMPS wheel, plugin build) on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.pfsph-installed
SOURCES := CMakeLists.txt pyproject.toml $(wildcard lammps-package/*.cpp lammps-package/*.h python/pfsph/*.py python/pfsph/*/*.py inputs/*.lmp)

.PHONY: all install demo test bench campaign figures clean lammps-openmpi test-openmpi test-openmpi-2021

all: install

$(VENV)/bin/python:
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP): $(VENV)/bin/python $(SOURCES)
	$(PY) -m pip install --quiet "scikit-build-core>=0.10" "lammps==2025.7.22.4.0" mpich pytest
	$(PY) -m pip install --quiet --no-build-isolation ".[test,campaign]"  # campaign: snakemake==9.27.1, snakemake-executor-plugin-slurm==2.8.0 (pyproject.toml)
	touch $(STAMP)

install: $(STAMP)

demo: install
	$(VENV)/bin/pfsph demo

test: install
	$(PY) -m pytest -q tests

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
	$(PY) calibration/stability_map.py laptop --figures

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
