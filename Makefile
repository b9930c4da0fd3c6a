# pfsph: `make demo` runs the demo, `make test` the test suite; both set up
# everything (virtual environment, LAMMPS wheel, plugin build) on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.pfsph-installed
SOURCES := CMakeLists.txt pyproject.toml $(wildcard lammps-package/*.cpp lammps-package/*.h python/pfsph/*.py python/pfsph/*/*.py inputs/*.lmp)

.PHONY: all install demo test bench campaign clean lammps-openmpi test-openmpi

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

# LAMMPS from Debian's source package built with Open MPI (cached in
# /var/cache/pfsph by version), pfsph as its plugin and compiled into it
lammps-openmpi:
	cluster/build-lammps-openmpi.sh all

# core tests against both Open MPI builds, and the plugin version check
test-openmpi: install
	cluster/test-openmpi.sh

clean:
	rm -rf build $(VENV) .pytest_cache
