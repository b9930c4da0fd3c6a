#!/usr/bin/env bash
# pfsph on a from-source LAMMPS with Open MPI (Debian 12 "bookworm").
#
#   cluster/build-lammps-openmpi.sh [lammps|plugin|intree|all|env]   (default: all)
#
#   lammps  Debian packages (compiler, Open MPI, dpkg-dev), deb-src entries,
#           the `lammps` source package, then LAMMPS built with BUILD_MPI=on
#           and installed (cmake --install) into $PFSPH_CACHE/lammps-<version>-openmpi.
#           Skipped when that install is complete (keyed by LAMMPS version).
#   plugin  pfsphplugin.so against that install: the top-level CMakeLists.txt
#           with -DPFSPH_USE_WHEEL=OFF -DCMAKE_PREFIX_PATH=<install>.
#   intree  a second LAMMPS build with the pfsph styles compiled in, through
#           -DCMAKE_PROJECT_lammps_INCLUDE=cmake/pfsph-in-tree.cmake.
#   env     print the shell variables (PFSPH_OPENMPI_*) of the builds.
#
# Environment: PFSPH_CACHE (default /var/cache/pfsph), PFSPH_JOBS (default nproc),
# PFSPH_LAMMPS_PACKAGES (LAMMPS packages, default "PLUGIN SPH DPD-MESO").
# Writes $PFSPH_CACHE/lammps-<version>-openmpi/env.sh with the paths for the tests.
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CACHE="${PFSPH_CACHE:-/var/cache/pfsph}"
JOBS="${PFSPH_JOBS:-$(nproc)}"
PACKAGES="${PFSPH_LAMMPS_PACKAGES:-PLUGIN SPH DPD-MESO}"
STEP="${1:-all}"

log() { printf '\n=== pfsph/openmpi: %s\n' "$*" >&2; }
die() { printf 'pfsph/openmpi: error: %s\n' "$*" >&2; exit 1; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# ---------------------------------------------------------------- Debian side

ensure_debs() {
  local need=()
  command -v cmake >/dev/null || need+=(cmake)
  command -v g++ >/dev/null || need+=(g++)
  command -v make >/dev/null || need+=(make)
  command -v mpicxx.openmpi >/dev/null || need+=(libopenmpi-dev)
  command -v mpirun.openmpi >/dev/null || need+=(openmpi-bin)
  command -v dpkg-source >/dev/null || need+=(dpkg-dev)
  command -v xz >/dev/null || need+=(xz-utils)
  if [ ${#need[@]} -gt 0 ]; then
    log "installing ${need[*]}"
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
  fi
}

# deb-src entries next to the deb ones (deb822 .sources files or sources.list)
ensure_deb_src() {
  if apt-cache showsrc lammps 2>/dev/null | grep -q '^Version:'; then return; fi
  log "enabling deb-src entries"
  local changed=0 f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    if grep -q '^Types: deb$' "$f"; then
      as_root sed -i 's/^Types: deb$/Types: deb deb-src/' "$f"; changed=1
    fi
  done
  if [ -f /etc/apt/sources.list ] && grep -q '^deb ' /etc/apt/sources.list \
     && ! grep -q '^deb-src ' /etc/apt/sources.list; then
    grep '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' | as_root tee -a /etc/apt/sources.list >/dev/null
    changed=1
  fi
  [ "$changed" = 1 ] || die "no deb entry found to add deb-src to (/etc/apt/sources.list.d/*.sources, /etc/apt/sources.list)"
  as_root apt-get update -qq
  apt-cache showsrc lammps | grep -q '^Version:' || die "apt-cache showsrc lammps finds no source package"
}

# unpacked LAMMPS source tree of Debian's `lammps` source package -> $SRC
fetch_source() {
  local debver
  debver="$(apt-cache showsrc lammps | sed -n 's/^Version: //p' | sort -V | tail -1)"
  local dir="$CACHE/src/$debver"
  if [ ! -f "$dir/.unpacked" ]; then
    log "downloading Debian source package lammps $debver"
    rm -rf "$dir"; mkdir -p "$dir"
    (cd "$dir" && apt-get source --download-only "lammps=$debver" >/dev/null 2>&1) \
      || die "apt-get source --download-only lammps=$debver failed"
    local orig
    orig="$(ls "$dir"/lammps_*.orig.tar.* | head -1)"
    # the upstream tree is all the build needs (Debian's patches are packaging only)
    mkdir -p "$dir/tree"
    tar -xf "$orig" -C "$dir/tree" --strip-components=1
    touch "$dir/.unpacked"
  fi
  SRC="$dir/tree"
  [ -f "$SRC/src/version.h" ] || die "$SRC/src/version.h missing"
  # "29 Sep 2021" -> 29Sep2021
  LAMMPS_VERSION="$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$SRC/src/version.h" | tr -d ' ')"
  [ -n "$LAMMPS_VERSION" ] || die "no LAMMPS_VERSION in $SRC/src/version.h"
  ROOT="$CACHE/lammps-$LAMMPS_VERSION-openmpi"
  PREFIX="$ROOT/install"
}

lammps_cmake_args() {
  local args=(-DCMAKE_BUILD_TYPE=Release -DBUILD_MPI=on -DBUILD_SHARED_LIBS=on
    -DMPI_CXX_COMPILER=mpicxx.openmpi -DMPI_C_COMPILER=mpicc.openmpi
    -DMPIEXEC_EXECUTABLE=/usr/bin/mpirun.openmpi
    -DCMAKE_INSTALL_LIBDIR=lib -DDOWNLOAD_POTENTIALS=off -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off)
  local p
  for p in $PACKAGES; do args+=("-DPKG_$p=on"); done
  printf '%s\n' "${args[@]}"
}

build_lammps() {
  if [ -f "$PREFIX/.complete" ]; then
    log "LAMMPS $LAMMPS_VERSION (Open MPI) cached in $PREFIX"
    return
  fi
  log "building LAMMPS $LAMMPS_VERSION with Open MPI ($PACKAGES) on $JOBS cores"
  local t0=$SECONDS
  rm -rf "$ROOT/build" "$PREFIX"; mkdir -p "$ROOT"
  mapfile -t args < <(lammps_cmake_args)
  nice cmake -S "$SRC/cmake" -B "$ROOT/build" "${args[@]}" \
    -DCMAKE_INSTALL_PREFIX="$PREFIX" -DCMAKE_INSTALL_RPATH="$PREFIX/lib" >"$ROOT/configure.log" 2>&1 \
    || { tail -30 "$ROOT/configure.log"; die "LAMMPS configure failed (log: $ROOT/configure.log)"; }
  nice cmake --build "$ROOT/build" -j "$JOBS" >"$ROOT/build.log" 2>&1 \
    || { tail -30 "$ROOT/build.log"; die "LAMMPS build failed (log: $ROOT/build.log)"; }
  cmake --install "$ROOT/build" >"$ROOT/install.log" 2>&1 || die "cmake --install failed"
  # the installed lmp must find this liblammps, not Debian's liblammps.so.0
  readelf -d "$PREFIX/bin/lmp" | grep -q "R*PATH.*$PREFIX/lib" || die "installed lmp has no RPATH $PREFIX/lib"
  echo "$LAMMPS_VERSION" >"$PREFIX/.complete"
  log "LAMMPS built and installed in $((SECONDS - t0)) s"
}

# --------------------------------------------------------------- pfsph side

build_plugin() {
  local b="$REPO/build/openmpi-plugin"
  log "pfsphplugin.so against $PREFIX"
  nice cmake -S "$REPO" -B "$b" -DPFSPH_USE_WHEEL=OFF -DCMAKE_PREFIX_PATH="$PREFIX" -DPFSPH_LAMMPS_SOURCE_DIR="$SRC" \
    -DCMAKE_CXX_COMPILER=g++ -DMPI_CXX_COMPILER=mpicxx.openmpi >"$b.configure.log" 2>&1 \
    || { cat "$b.configure.log"; die "plugin configure failed"; }
  nice cmake --build "$b" -j "$JOBS" >"$b.build.log" 2>&1 \
    || { tail -40 "$b.build.log"; die "plugin build failed"; }
  PLUGIN="$b/pfsphplugin.so"
}

# The in-tree build lives in the cache too (one per LAMMPS version) and
# compiles a copy of the package sources kept at a fixed path, so that a
# fresh checkout rebuilds only what changed.  flock: one CI run at a time.
build_intree() {
  local stage="$ROOT/pfsph-src" b="$ROOT/build-intree" f rel
  exec 9>"$ROOT/.intree.lock"
  flock 9
  mkdir -p "$stage/cmake" "$stage/lammps-package"
  for f in "$REPO"/cmake/pfsph-in-tree.cmake "$REPO"/lammps-package/*.cpp "$REPO"/lammps-package/*.h; do
    rel="${f#"$REPO"/}"
    cmp -s "$f" "$stage/$rel" || cp "$f" "$stage/$rel"
  done
  for f in "$stage"/lammps-package/*; do
    [ -e "$REPO/lammps-package/$(basename "$f")" ] || rm -f "$f"
  done
  log "LAMMPS $LAMMPS_VERSION with pfsph compiled in ($b)"
  local t0=$SECONDS
  mapfile -t args < <(lammps_cmake_args)
  nice cmake -S "$SRC/cmake" -B "$b" "${args[@]}" -DPKG_PLUGIN=off \
    -DCMAKE_PROJECT_lammps_INCLUDE="$stage/cmake/pfsph-in-tree.cmake" >"$b.configure.log" 2>&1 \
    || { tail -30 "$b.configure.log"; die "in-tree configure failed (log: $b.configure.log)"; }
  nice cmake --build "$b" -j "$JOBS" >"$b.build.log" 2>&1 \
    || { tail -40 "$b.build.log"; die "in-tree build failed (log: $b.build.log)"; }
  flock -u 9
  INTREE_LMP="$b/lmp"
  log "in-tree build done in $((SECONDS - t0)) s"
}

write_env() {
  local e="$ROOT/env.sh"
  {
    echo "# written by cluster/build-lammps-openmpi.sh"
    echo "PFSPH_OPENMPI_LAMMPS_VERSION='$LAMMPS_VERSION'"
    echo "PFSPH_OPENMPI_PREFIX='$PREFIX'"
    echo "PFSPH_OPENMPI_LMP='$PREFIX/bin/lmp'"
    echo "PFSPH_OPENMPI_PLUGIN='${PLUGIN:-$REPO/build/openmpi-plugin/pfsphplugin.so}'"
    echo "PFSPH_OPENMPI_INTREE_LMP='${INTREE_LMP:-$ROOT/build-intree/lmp}'"
    echo "PFSPH_OPENMPI_MPIEXEC='mpirun.openmpi --allow-run-as-root --oversubscribe'"
  } >"$e"
  cat "$e"
}

ensure_debs
ensure_deb_src
fetch_source
case "$STEP" in
  lammps) build_lammps ;;
  plugin) build_lammps; build_plugin ;;
  intree) build_intree ;;
  all) build_lammps; build_plugin; build_intree ;;
  env) ;;
  *) die "unknown step '$STEP' (lammps, plugin, intree, all, env)" ;;
esac
write_env
