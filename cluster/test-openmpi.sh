#!/usr/bin/env bash
# The core tests (reference forces, 1 vs 2 ranks, restart) and the version
# check against the Open MPI builds of cluster/build-lammps-openmpi.sh, for
# each LAMMPS version of PFSPH_LAMMPS (default "2025"): pfsph as a plugin of
# the installed LAMMPS, and pfsph compiled into LAMMPS.  Where that LAMMPS
# has the OPENMP package (2025), also the /omp styles' tests (tests/plugin/test_omp.py:
# -sf omp, package omp, 2 Open MPI ranks x 2 threads), plugin and in-tree.
#   cluster/test-openmpi.sh [pytest arguments]      (run by `make test-openmpi`)
#   PFSPH_LAMMPS="2025 2021" cluster/test-openmpi.sh   (`make test-openmpi-2021`: 2021 alone)
# PFSPH_SYNTAX (default "2021"): versions whose LAMMPS is not built here but
# whose headers every pfsph source must compile against (build step `syntax`:
# the code paths of LAMMPS before 2 Aug 2023); skipped for a version in PFSPH_LAMMPS.
# PFSPH_PYTHON: the Python of the test environment (default .venv/bin/python).
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$REPO"
PY="${PFSPH_PYTHON:-$REPO/.venv/bin/python}"
[ -x "$PY" ] || { echo "run 'make install' first (the tests run in .venv)" >&2; exit 1; }
VERSIONS="${PFSPH_LAMMPS:-2025}"
SYNTAX="${PFSPH_SYNTAX-2021}"

t_all=$SECONDS
CORE=(tests/plugin/test_reference_forces.py tests/plugin/test_parallel.py tests/plugin/test_restart_adapt.py
      tests/plugin/test_noise.py)
WHEEL_PLUGIN="$("$PY" -c 'from pfsph.plugin import plugin_path; print(plugin_path())')"
WHEEL_LMP="$(dirname "$PY")/lmp"

stage() {    # stage LABEL pytest-arguments...: one pytest run, timed
  local label="$1" t0=$SECONDS
  shift
  echo "=== $label"
  "$PY" -m pytest -q -p no:cacheprovider "$@"
  echo "=== $label: $((SECONDS - t0)) s"
}

for v in $SYNTAX; do
  case " $VERSIONS " in *" $v "*) continue ;; esac
  t0=$SECONDS
  PFSPH_LAMMPS="$v" cluster/build-lammps-openmpi.sh syntax
  echo "=== LAMMPS $v headers: syntax check done in $((SECONDS - t0)) s"
done

for v in $VERSIONS; do
  t0=$SECONDS
  PFSPH_LAMMPS="$v" cluster/build-lammps-openmpi.sh all >/dev/null
  # shellcheck disable=SC1090
  . <(PFSPH_LAMMPS="$v" cluster/build-lammps-openmpi.sh env 2>/dev/null)
  echo "=== Open MPI builds of LAMMPS $PFSPH_OPENMPI_LAMMPS_VERSION ready after $((SECONDS - t0)) s"
  OMP=()
  case " $PFSPH_OPENMPI_PACKAGES " in *" OPENMP "*) OMP=(tests/plugin/test_omp.py) ;; esac
  export PFSPH_MPIEXEC="$PFSPH_OPENMPI_MPIEXEC"

  # the foreign LAMMPS and plugin of the version check: the wheel's (22 Jul 2025)
  PFSPH_LMP="$PFSPH_OPENMPI_LMP" PFSPH_PLUGIN="$PFSPH_OPENMPI_PLUGIN" \
    PFSPH_FOREIGN_LMP="$WHEEL_LMP" PFSPH_FOREIGN_PLUGIN="$WHEEL_PLUGIN" \
    stage "$PFSPH_OPENMPI_LAMMPS_VERSION plugin: $PFSPH_OPENMPI_PLUGIN in $PFSPH_OPENMPI_LMP" \
    "${CORE[@]}" "${OMP[@]}" tests/plugin/test_version_check.py "$@"

  PFSPH_LMP="$PFSPH_OPENMPI_INTREE_LMP" PFSPH_PLUGIN="" \
    stage "$PFSPH_OPENMPI_LAMMPS_VERSION in-tree: $PFSPH_OPENMPI_INTREE_LMP" \
    "${CORE[@]}" "${OMP[@]}" "$@"
  echo "=== LAMMPS $PFSPH_OPENMPI_LAMMPS_VERSION done in $((SECONDS - t0)) s"
done
echo "=== Open MPI stage ($VERSIONS) done in $((SECONDS - t_all)) s"
