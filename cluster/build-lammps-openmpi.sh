#!/usr/bin/env bash
# pfsph on a from-source LAMMPS with Open MPI (Debian 12 "bookworm").
#
#   cluster/build-lammps-openmpi.sh [source|lammps|plugin|intree|all|syntax|env]   (default: all)
#
#   source  the Debian source package of the chosen LAMMPS version, its
#           upstream tarball checked against a pinned size and SHA-256, unpacked.
#   lammps  LAMMPS built with BUILD_MPI=on against Open MPI and installed
#           (cmake --install) into $PFSPH_CACHE/lammps-<version>-openmpi/install.
#           Skipped when that install is complete.
#   plugin  pfsphplugin.so against that install: the top-level CMakeLists.txt
#           with -DPFSPH_USE_WHEEL=OFF -DCMAKE_PREFIX_PATH=<install>,
#           in build/openmpi-plugin-<version>/.
#   intree  a second LAMMPS build with the pfsph styles compiled in, through
#           -DCMAKE_PROJECT_lammps_INCLUDE=cmake/pfsph-in-tree.cmake.
#   syntax  no LAMMPS build: every pfsph source compiled -fsyntax-only against
#           the headers of the version's source tree (seconds; for 2021 the
#           code paths of LAMMPS versions before 2 Aug 2023).
#   env     print the shell variables (PFSPH_OPENMPI_*) of the builds.
#
# PFSPH_LAMMPS: the LAMMPS version(s), a list done in order (default "2025"):
#   2025  LAMMPS 4 Feb 2025, Debian trixie's source package 20250204+dfsg.1-2,
#         fetched through a trixie deb-src entry (source packages only; the
#         machine stays bookworm), packages PLUGIN SPH DPD-MESO OPENMP
#   2021  LAMMPS 29 Sep 2021 (Update 2), Debian bookworm's source package
#         20220106.git7586adbb6a+ds1-2, packages PLUGIN SPH DPD-MESO
# Other environment: PFSPH_CACHE (default /var/cache/pfsph), PFSPH_JOBS (default
# nproc), PFSPH_LAMMPS_PACKAGES (replaces the version's package list).
# Writes build/openmpi-<version>.env (in this checkout) with the paths for the tests.
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CACHE="${PFSPH_CACHE:-/var/cache/pfsph}"
JOBS="${PFSPH_JOBS:-$(nproc)}"
VERSIONS="${PFSPH_LAMMPS:-2025}"
STEP="${1:-all}"
TRIXIE_SOURCES=/etc/apt/sources.list.d/pfsph-trixie-src.sources

log() { printf '\n=== pfsph/openmpi: %s\n' "$*" >&2; }
die() { printf 'pfsph/openmpi: error: %s\n' "$*" >&2; exit 1; }
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# The versions.  ORIG_SIZE / ORIG_SHA256: the upstream tarball as listed in
# the Sources index of the suite (apt-cache showsrc lammps, Checksums-Sha256),
# measured once and pinned here, so that a changed or truncated download stops
# the build (for 2025, apt-get's exit status says nothing: see fetch_source).
select_version() {
  case "$1" in
    2025)
      DEBVER=20250204+dfsg.1-2
      SUITE=trixie
      ORIG=lammps_20250204+dfsg.1.orig.tar.xz
      ORIG_SIZE=132367436
      ORIG_SHA256=3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7
      DEFAULT_PACKAGES="PLUGIN SPH DPD-MESO OPENMP"
      ;;
    2021)
      DEBVER=20220106.git7586adbb6a+ds1-2
      SUITE=bookworm
      ORIG=lammps_20220106.git7586adbb6a+ds1.orig.tar.xz
      ORIG_SIZE=80348740
      ORIG_SHA256=65146c615ad24d8b8bc64f4e05e86226a7f1fdb45c0b5ea9416562b9f3863082
      DEFAULT_PACKAGES="PLUGIN SPH DPD-MESO"
      ;;
    *) die "unknown PFSPH_LAMMPS version '$1' (2025 or 2021, or a list such as '2025 2021')" ;;
  esac
  PACKAGES="${PFSPH_LAMMPS_PACKAGES:-$DEFAULT_PACKAGES}"
}

# ---------------------------------------------------------------- Debian side

ensure_debs() {
  local need=()
  command -v cmake >/dev/null || need+=(cmake)
  command -v g++ >/dev/null || need+=(g++)
  command -v make >/dev/null || need+=(make)
  command -v mpicxx.openmpi >/dev/null || need+=(libopenmpi-dev)
  command -v mpirun.openmpi >/dev/null || need+=(openmpi-bin)
  command -v xz >/dev/null || need+=(xz-utils)
  if [ ${#need[@]} -gt 0 ]; then
    log "installing ${need[*]}"
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
  fi
}

# (grep -F on a string, not a pipe into grep -q: with pipefail, apt-cache killed by
# SIGPIPE when grep stops reading would turn a found version into a failure)
has_source_version() {
  local versions
  versions="$(apt-cache showsrc lammps 2>/dev/null | sed -n 's/^Version: //p')" || true
  grep -qxF -- "$1" <<<"$versions"
}

# bookworm: deb-src next to the deb entries (deb822 .sources files or sources.list)
enable_bookworm_src() {
  local changed=0 f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] && [ "$f" != "$TRIXIE_SOURCES" ] || continue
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
}

# trixie: one file of its own, deb-src only, so that no trixie binary package
# can ever be installed on this bookworm machine; rewritten only if it differs
enable_trixie_src() {
  local want
  want="$(cat <<'EOF'
# written by pfsph's cluster/build-lammps-openmpi.sh: Debian trixie SOURCE packages
# only (LAMMPS 4 Feb 2025 for apt-get source); never add a binary `deb` type here
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: trixie
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
)"
  if [ "$(cat "$TRIXIE_SOURCES" 2>/dev/null)" != "$want" ]; then
    printf '%s\n' "$want" | as_root tee "$TRIXIE_SOURCES" >/dev/null
  fi
}

ensure_source_index() {
  if has_source_version "$DEBVER"; then return; fi
  log "enabling the $SUITE deb-src entries for lammps $DEBVER"
  local t0=$SECONDS
  case "$SUITE" in
    bookworm) enable_bookworm_src ;;
    trixie) enable_trixie_src ;;
  esac
  as_root apt-get update -qq
  has_source_version "$DEBVER" || die "apt-cache showsrc lammps lists no version $DEBVER after apt-get update"
  # the machine must stay bookworm: no binary package list of trixie may be known to apt
  local policy
  policy="$(apt-cache policy 2>/dev/null)" || true
  if grep -q 'n=trixie' <<<"$policy"; then
    die "apt knows binary packages of trixie (apt-cache policy); only deb-src of trixie is allowed"
  fi
  log "apt source index ready in $((SECONDS - t0)) s"
}

orig_ok() {
  [ -f "$1" ] && [ "$(stat -c %s "$1")" = "$ORIG_SIZE" ] \
    && [ "$(sha256sum "$1" | cut -d' ' -f1)" = "$ORIG_SHA256" ]
}

# unpacked LAMMPS source tree of the version's Debian source package -> $SRC.
# For 2025 `apt-get source --download-only` fetches the orig and debian
# tarballs but the mirror answers 404 for the .dsc, so apt exits 100: its
# status is ignored and the orig tarball is checked by size and SHA-256.
# The upstream tree is all the build needs (Debian's patches are packaging only).
fetch_source() {
  local dir="$CACHE/src/$DEBVER"
  if [ ! -f "$dir/.unpacked" ]; then
    ensure_source_index
    mkdir -p "$dir"
    local t0=$SECONDS
    if ! orig_ok "$dir/$ORIG"; then
      log "downloading Debian source package lammps $DEBVER"
      rm -f "$dir/$ORIG"
      local rc=0
      (cd "$dir" && apt-get source --download-only "lammps=$DEBVER") >"$dir/apt-get-source.log" 2>&1 || rc=$?
      orig_ok "$dir/$ORIG" || {
        tail -15 "$dir/apt-get-source.log" >&2
        die "apt-get source --download-only lammps=$DEBVER (exit $rc) gave no $ORIG of $ORIG_SIZE bytes and SHA-256 $ORIG_SHA256 (log: $dir/apt-get-source.log)"
      }
      log "downloaded and verified $ORIG in $((SECONDS - t0)) s (apt-get exit $rc)"
    fi
    t0=$SECONDS
    rm -rf "$dir/tree"; mkdir -p "$dir/tree"
    tar -xf "$dir/$ORIG" -C "$dir/tree" --strip-components=1
    touch "$dir/.unpacked"
    log "unpacked in $((SECONDS - t0)) s"
  fi
  SRC="$dir/tree"
  [ -f "$SRC/src/version.h" ] || die "$SRC/src/version.h missing"
  # "29 Sep 2021" -> 29Sep2021
  LAMMPS_VERSION="$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$SRC/src/version.h" | tr -d ' ')"
  [ -n "$LAMMPS_VERSION" ] || die "no LAMMPS_VERSION in $SRC/src/version.h"
  ROOT="$CACHE/lammps-$LAMMPS_VERSION-openmpi"
  PREFIX="$ROOT/install"
  PLUGIN_BUILD="$REPO/build/openmpi-plugin-$LAMMPS_VERSION"
  ENV_FILE="$REPO/build/openmpi-$LAMMPS_VERSION.env"
}

lammps_cmake_args() {
  local args=(-DCMAKE_BUILD_TYPE=Release -DBUILD_MPI=on -DBUILD_SHARED_LIBS=on
    -DMPI_CXX_COMPILER=mpicxx.openmpi -DMPI_C_COMPILER=mpicc.openmpi
    -DMPIEXEC_EXECUTABLE=/usr/bin/mpirun.openmpi
    -DCMAKE_INSTALL_LIBDIR=lib -DDOWNLOAD_POTENTIALS=off -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off)
  local p
  for p in $PACKAGES; do args+=("-DPKG_$p=on"); done
  # the OPENMP package (package omp, -sf omp) needs LAMMPS built with OpenMP;
  # in the in-tree build this also compiles pfsph's /omp styles with OpenMP
  case " $PACKAGES " in *" OPENMP "*) args+=(-DBUILD_OMP=on) ;; esac
  printf '%s\n' "${args[@]}"
}

build_lammps() {
  local done=""
  [ -f "$PREFIX/.complete" ] && done="$(cat "$PREFIX/.complete")"
  # (an install of the earlier script holds the version alone: its packages were PLUGIN SPH DPD-MESO)
  [ "$done" = "$LAMMPS_VERSION" ] && done="$LAMMPS_VERSION PLUGIN SPH DPD-MESO"
  if [ "$done" = "$LAMMPS_VERSION $PACKAGES" ]; then
    log "LAMMPS $LAMMPS_VERSION (Open MPI, $PACKAGES) cached in $PREFIX"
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
  local dyn
  dyn="$(readelf -d "$PREFIX/bin/lmp")"
  grep -q "R*PATH.*$PREFIX/lib" <<<"$dyn" || die "installed lmp has no RPATH $PREFIX/lib"
  echo "$LAMMPS_VERSION $PACKAGES" >"$PREFIX/.complete"
  log "LAMMPS $LAMMPS_VERSION built and installed in $((SECONDS - t0)) s"
}

# --------------------------------------------------------------- pfsph side

build_plugin() {
  local b="$PLUGIN_BUILD"
  log "pfsphplugin.so against $PREFIX"
  local t0=$SECONDS
  mkdir -p "$REPO/build"
  nice cmake -S "$REPO" -B "$b" -DPFSPH_USE_WHEEL=OFF -DCMAKE_PREFIX_PATH="$PREFIX" -DPFSPH_LAMMPS_SOURCE_DIR="$SRC" \
    -DCMAKE_CXX_COMPILER=g++ -DMPI_CXX_COMPILER=mpicxx.openmpi >"$b.configure.log" 2>&1 \
    || { cat "$b.configure.log"; die "plugin configure failed"; }
  nice cmake --build "$b" -j "$JOBS" >"$b.build.log" 2>&1 \
    || { tail -40 "$b.build.log"; die "plugin build failed"; }
  PLUGIN="$b/pfsphplugin.so"
  log "plugin built in $((SECONDS - t0)) s"
}

# The in-tree build lives in the cache too (one per LAMMPS version) and
# compiles a copy of the package sources kept at a fixed path, so that a
# fresh checkout rebuilds only what changed.  flock: one CI run at a time.
build_intree() {
  local stage="$ROOT/pfsph-src" b="$ROOT/build-intree" f rel
  mkdir -p "$ROOT"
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

# Every pfsph source compiled (-fsyntax-only) against the headers of the
# version's LAMMPS source tree, with that version's PFSPH_LAMMPS_VERSION_NUMBER:
# seconds instead of a LAMMPS build, and it catches a C++ spelling that this
# LAMMPS lacks (for 2021: the PFSPH_LEGACY_LAMMPS_API branches of
# pfsph_lammps_compat.h and the styles).  It links and runs nothing.
syntax_check() {
  local text number t0=$SECONDS f n=0
  text="$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$SRC/src/version.h")"
  number="$(echo "$text" | awk 'BEGIN { split("Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec", m, " ");
                   for (i = 1; i <= 12; i++) idx[m[i]] = i }
           { printf "%04d%02d%02d", $3, idx[$2], $1 }')"
  [ ${#number} = 8 ] || die "cannot read the version number from $SRC/src/version.h"
  log "pfsph sources against the LAMMPS $LAMMPS_VERSION headers ($number), -fsyntax-only"
  for f in "$REPO"/lammps-package/*.cpp; do
    nice mpicxx.openmpi -std=c++17 -fsyntax-only -fopenmp -Wall -DLAMMPS_SMALLBIG \
      -DPFSPH_LAMMPS_VERSION_NUMBER="$number" -DPFSPH_LAMMPS_VERSION="\"$text\"" \
      -I"$REPO/lammps-package" -I"$SRC/src" "$f" \
      || die "$(basename "$f") does not compile against the LAMMPS $LAMMPS_VERSION headers"
    n=$((n + 1))
  done
  log "$n sources compile against LAMMPS $LAMMPS_VERSION ($((SECONDS - t0)) s)"
}

write_env() {
  mkdir -p "$REPO/build"
  {
    echo "# written by cluster/build-lammps-openmpi.sh (PFSPH_LAMMPS=$1)"
    echo "PFSPH_OPENMPI_LAMMPS_VERSION='$LAMMPS_VERSION'"
    echo "PFSPH_OPENMPI_PACKAGES='$PACKAGES'"
    echo "PFSPH_OPENMPI_SRC='$SRC'"
    echo "PFSPH_OPENMPI_PREFIX='$PREFIX'"
    echo "PFSPH_OPENMPI_LMP='$PREFIX/bin/lmp'"
    echo "PFSPH_OPENMPI_PLUGIN='${PLUGIN:-$PLUGIN_BUILD/pfsphplugin.so}'"
    echo "PFSPH_OPENMPI_INTREE_LMP='${INTREE_LMP:-$ROOT/build-intree/lmp}'"
    echo "PFSPH_OPENMPI_MPIEXEC='mpirun.openmpi --allow-run-as-root --oversubscribe'"
  } >"$ENV_FILE"
  cat "$ENV_FILE"
}

case "$STEP" in
  source|lammps|plugin|intree|all|syntax|env) ;;
  *) die "unknown step '$STEP' (source, lammps, plugin, intree, all, syntax, env)" ;;
esac
ensure_debs
for v in $VERSIONS; do
  select_version "$v"
  PLUGIN="" INTREE_LMP=""
  fetch_source
  case "$STEP" in
    lammps) build_lammps ;;
    plugin) build_lammps; build_plugin ;;
    intree) build_intree ;;
    all) build_lammps; build_plugin; build_intree ;;
    syntax) syntax_check; continue ;;
  esac
  write_env "$v"
done
