# pfsph compiled into liblammps / lmp themselves (no plugin), without
# touching LAMMPS's files.  Give this file to LAMMPS's own CMake build:
#
#   cmake -S <lammps>/cmake -B build-lammps -DBUILD_MPI=on -DPKG_SPH=on ... \
#         -DCMAKE_PROJECT_lammps_INCLUDE=<pfsph>/cmake/pfsph-in-tree.cmake
#
# CMake includes it right after LAMMPS's `project(lammps ...)`, before the
# `lammps` target exists, so the work is deferred to the end of LAMMPS's
# CMakeLists.txt.  There the pfsph sources join the `lammps` target and the
# pfsph style headers (PairStyle / FixStyle blocks) are registered with
# LAMMPS's own RegisterStyles() / GenerateStyleHeaders(), which rewrite
# style_pair.h and style_fix.h in the build tree.  Those two functions are
# LAMMPS-internal; tested with LAMMPS 4 Feb 2025 (Debian 13's source package)
# and 29 Sep 2021 (Debian 12's).
#
# The /omp styles (pair pfsph/omp, fix pfsph/density/omp) need LAMMPS's
# OPENMP package (-DPKG_OPENMP=on: `package omp`, `-sf omp`), which needs
# -DBUILD_OMP=on; BUILD_OMP also compiles the pfsph sources with OpenMP.

set(PFSPH_IN_TREE_TESTED "4 Feb 2025 and 29 Sep 2021")

if(NOT PROJECT_NAME STREQUAL "lammps")
  message(FATAL_ERROR "pfsph-in-tree.cmake is meant for LAMMPS's CMake build "
    "(-DCMAKE_PROJECT_lammps_INCLUDE=...), not for project '${PROJECT_NAME}'")
endif()
if(CMAKE_VERSION VERSION_LESS 3.19)
  message(FATAL_ERROR "pfsph in-tree build needs CMake >= 3.19 (cmake_language(DEFER)), "
    "this is ${CMAKE_VERSION}; or build the plugin instead (top-level CMakeLists.txt, -DPFSPH_USE_WHEEL=OFF)")
endif()

get_filename_component(PFSPH_PACKAGE_DIR "${CMAKE_CURRENT_LIST_DIR}/../lammps-package" ABSOLUTE)
if(NOT EXISTS "${PFSPH_PACKAGE_DIR}/pair_pfsph.cpp")
  message(FATAL_ERROR "pfsph: ${PFSPH_PACKAGE_DIR}/pair_pfsph.cpp not found")
endif()

function(pfsph_in_tree_add)
  foreach(_cmd RegisterStyles GenerateStyleHeaders)
    if(NOT COMMAND ${_cmd})
      message(FATAL_ERROR "pfsph: this LAMMPS CMake build has no ${_cmd}() function, which the "
        "pfsph in-tree build uses to register its styles (tested with LAMMPS ${PFSPH_IN_TREE_TESTED}). "
        "Build pfsph as a plugin instead (top-level CMakeLists.txt, -DPFSPH_USE_WHEEL=OFF).")
    endif()
  endforeach()
  if(NOT TARGET lammps OR NOT LAMMPS_STYLE_HEADERS_DIR OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/version.h")
    message(FATAL_ERROR "pfsph: no `lammps` target, LAMMPS_STYLE_HEADERS_DIR or "
      "LAMMPS_SOURCE_DIR/version.h at the end of LAMMPS's CMakeLists.txt "
      "(tested with LAMMPS ${PFSPH_IN_TREE_TESTED})")
  endif()

  # "29 Sep 2021" -> 20210929 for pfsph_lammps_compat.h
  file(STRINGS "${LAMMPS_SOURCE_DIR}/version.h" _line REGEX "#define LAMMPS_VERSION ")
  if(NOT _line MATCHES "\"([0-9]+) ([A-Za-z]+) ([0-9]+)\"")
    message(FATAL_ERROR "pfsph: cannot read LAMMPS_VERSION from ${LAMMPS_SOURCE_DIR}/version.h")
  endif()
  set(_version "${CMAKE_MATCH_1} ${CMAKE_MATCH_2} ${CMAKE_MATCH_3}")
  set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  list(FIND _months "${CMAKE_MATCH_2}" _m)
  math(EXPR _number "${CMAKE_MATCH_3} * 10000 + (${_m} + 1) * 100 + ${CMAKE_MATCH_1}")

  set(_sources
    ${PFSPH_PACKAGE_DIR}/pair_pfsph.cpp
    ${PFSPH_PACKAGE_DIR}/fix_pfsph_density.cpp
    ${PFSPH_PACKAGE_DIR}/fix_pfsph_dt.cpp
    ${PFSPH_PACKAGE_DIR}/fix_pfsph_check.cpp
    ${PFSPH_PACKAGE_DIR}/fix_pfsph_wall_active.cpp
    ${PFSPH_PACKAGE_DIR}/pair_pfsph_omp.cpp
    ${PFSPH_PACKAGE_DIR}/fix_pfsph_density_omp.cpp)
  target_sources(lammps PRIVATE ${_sources})
  target_include_directories(lammps PRIVATE ${PFSPH_PACKAGE_DIR})
  set_property(SOURCE ${_sources} APPEND PROPERTY COMPILE_DEFINITIONS
    PFSPH_LAMMPS_VERSION_NUMBER=${_number})
  set_property(SOURCE ${_sources} APPEND PROPERTY COMPILE_OPTIONS -fno-math-errno)
  # the pair loops' `#pragma omp simd` (vectorisation only, no OpenMP runtime)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-fopenmp-simd PFSPH_HAVE_OPENMP_SIMD)
  if(PFSPH_HAVE_OPENMP_SIMD)
    set_property(SOURCE ${_sources} APPEND PROPERTY COMPILE_OPTIONS -fopenmp-simd)
  endif()

  RegisterStyles(${PFSPH_PACKAGE_DIR})
  GenerateStyleHeaders(${LAMMPS_STYLE_HEADERS_DIR})
  # the /omp styles are threaded when LAMMPS itself is built with OpenMP
  # (BUILD_OMP, which compiles every source of the lammps target with it),
  # and usable only with the OPENMP package, which provides `package omp`
  if(NOT BUILD_OMP)
    message(STATUS "pfsph: BUILD_OMP is off: pair pfsph/omp and fix pfsph/density/omp run on one thread")
  endif()
  if(NOT PKG_OPENMP)
    message(STATUS "pfsph: PKG_OPENMP is off: no `package omp` / -sf omp, so the /omp styles "
      "cannot be used (the plain styles can); -DPKG_OPENMP=on -DBUILD_OMP=on for them")
  endif()
  message(STATUS "pfsph: pair pfsph(/omp), fix pfsph/density(/omp), fix pfsph/dt, fix pfsph/check, fix pfsph/wall/active compiled into LAMMPS "
    "${_version} (${PFSPH_PACKAGE_DIR})")
endfunction()

cmake_language(DEFER DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" CALL pfsph_in_tree_add)
