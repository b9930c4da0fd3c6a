#!/usr/bin/env bash
# The core tests (reference forces, 1 vs 2 ranks, restart) and the version
# check against the Open MPI builds of cluster/build-lammps-openmpi.sh:
# pfsph as a plugin of the installed LAMMPS, and pfsph compiled into LAMMPS.
#   cluster/test-openmpi.sh [pytest arguments]      (run by `make test-openmpi`)
set -euo pipefail
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$REPO"
PY="$REPO/.venv/bin/python"
[ -x "$PY" ] || { echo "run 'make install' first (the tests run in .venv)" >&2; exit 1; }

t0=$SECONDS
cluster/build-lammps-openmpi.sh all >/dev/null
# shellcheck disable=SC1090
. "${PFSPH_CACHE:-/var/cache/pfsph}/lammps-$(cluster/build-lammps-openmpi.sh env | sed -n "s/^PFSPH_OPENMPI_LAMMPS_VERSION='\(.*\)'/\1/p")-openmpi/env.sh"
echo "=== Open MPI builds ready after $((SECONDS - t0)) s (LAMMPS $PFSPH_OPENMPI_LAMMPS_VERSION)"

CORE=(tests/test_reference_forces.py tests/test_parallel.py tests/test_restart_adapt.py)
WHEEL_PLUGIN="$("$PY" -c 'from pfsph.plugin import plugin_path; print(plugin_path())')"
export PFSPH_MPIEXEC="$PFSPH_OPENMPI_MPIEXEC"

echo "=== plugin: $PFSPH_OPENMPI_PLUGIN in $PFSPH_OPENMPI_LMP"
PFSPH_LMP="$PFSPH_OPENMPI_LMP" PFSPH_PLUGIN="$PFSPH_OPENMPI_PLUGIN" \
  PFSPH_FOREIGN_LMP="$REPO/.venv/bin/lmp" PFSPH_FOREIGN_PLUGIN="$WHEEL_PLUGIN" \
  "$PY" -m pytest -q -p no:cacheprovider "${CORE[@]}" tests/test_version_check.py "$@"

echo "=== in-tree: $PFSPH_OPENMPI_INTREE_LMP"
PFSPH_LMP="$PFSPH_OPENMPI_INTREE_LMP" \
  "$PY" -m pytest -q -p no:cacheprovider "${CORE[@]}" "$@"
echo "=== Open MPI stage done in $((SECONDS - t0)) s"
