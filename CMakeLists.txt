# pfsph: pairwise-force SPH styles for LAMMPS, built as a LAMMPS plugin.
#
# Two ways to find LAMMPS:
#   * the PyPI wheel (default when Python can find the `lammps` package):
#     headers in <wheel>/include/lammps, MPI from the PyPI `mpich` package.
#     Give -DLAMMPS_WHEEL_DIR=<site-packages>/lammps to pick one explicitly.
#   * an installed LAMMPS (cmake --install prefix of a from-source build):
#     -DPFSPH_USE_WHEEL=OFF -DCMAKE_PREFIX_PATH=<prefix>  (uses find_package(LAMMPS)).
cmake_minimum_required(VERSION 3.16)
project(pfsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PFSPH_USE_WHEEL "Build against the LAMMPS PyPI wheel (else find_package(LAMMPS))" ON)
set(LAMMPS_WHEEL_DIR "" CACHE PATH "Folder of the lammps Python package of the wheel")
set(PFSPH_LAMMPS_SOURCE_DIR "" CACHE PATH
  "LAMMPS source tree of an installed LAMMPS whose install lacks fmt/ (LAMMPS before 2023)")
set(PFSPH_INSTALL_DIR "lib" CACHE STRING "Install folder of pfsphplugin.so")
# The plugin is compiled where it is installed (pip builds it from source), so by
# default it uses every instruction the build machine has.  Switch off for a
# cluster whose login node differs from its compute nodes.
option(PFSPH_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
# pair pfsph/omp and fix pfsph/density/omp use OpenMP threads; without OpenMP
# they are still built and registered, and run on one thread
option(PFSPH_OPENMP "Thread the /omp styles with OpenMP" ON)

set(PFSPH_SOURCES
  lammps-package/pair_pfsph.cpp
  lammps-package/fix_pfsph_density.cpp
  lammps-package/fix_pfsph_dt.cpp
  lammps-package/fix_pfsph_check.cpp
  lammps-package/fix_pfsph_wall_active.cpp
  lammps-package/pair_pfsph_omp.cpp
  lammps-package/fix_pfsph_density_omp.cpp
  lammps-package/pfsph_register.cpp)

# LAMMPS's CMake package version, "2025.7.22.4" (2023 and later) or "20210929"
# (older releases), -> "22 Jul 2025", the form of LAMMPS's own version string,
# and 20250722 (PFSPH_LAMMPS_VERSION_NUMBER, read by pfsph_lammps_compat.h)
function(pfsph_lammps_version numeric outvar outnumber)
  if(numeric MATCHES "^([0-9][0-9][0-9][0-9])\\.([0-9]+)\\.([0-9]+)")
  elseif(numeric MATCHES "^([0-9][0-9][0-9][0-9])([0-9][0-9])([0-9][0-9])$")
  else()
    message(FATAL_ERROR "pfsph: cannot read LAMMPS version from '${numeric}'")
  endif()
  set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
  math(EXPR _m "${CMAKE_MATCH_2} - 1")
  list(GET _months ${_m} _month)
  math(EXPR _day "${CMAKE_MATCH_3}")
  math(EXPR _number "${CMAKE_MATCH_1} * 10000 + (${_m} + 1) * 100 + ${_day}")
  set(${outvar} "${_day} ${_month} ${CMAKE_MATCH_1}" PARENT_SCOPE)
  set(${outnumber} "${_number}" PARENT_SCOPE)
endfunction()

# Two files: pfsphplugin.so, the one LAMMPS loads, is a loader that checks the
# LAMMPS version with calls that exist in every version and only then opens
# pfsphstyles.so (the styles) from its own folder; see pfsph_plugin.cpp.
add_library(pfsphstyles MODULE ${PFSPH_SOURCES})
add_library(pfsphplugin MODULE lammps-package/pfsph_plugin.cpp)
target_link_libraries(pfsphplugin PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(pfsphplugin PRIVATE PFSPH_STYLES_LIBRARY="pfsphstyles.so")
set_target_properties(pfsphplugin pfsphstyles PROPERTIES PREFIX "" SUFFIX ".so"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(pfsphstyles PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lammps-package)
target_compile_definitions(pfsphstyles PRIVATE PFSPH_VERSION="${PROJECT_VERSION}")
# sqrt without the errno branch (the styles never read errno)
target_compile_options(pfsphstyles PRIVATE -fno-math-errno)
# the pair loops' `#pragma omp simd` (vectorisation only: no OpenMP runtime is needed for it)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fopenmp-simd PFSPH_HAVE_OPENMP_SIMD)
if(PFSPH_HAVE_OPENMP_SIMD)
  target_compile_options(pfsphstyles PRIVATE -fopenmp-simd)
endif()
if(PFSPH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native" PFSPH_HAVE_MARCH_NATIVE)
  if(PFSPH_HAVE_MARCH_NATIVE)
    target_compile_options(pfsphstyles PRIVATE -march=native)
    # GCC and Clang vectorise with 256-bit registers even where AVX-512 exists;
    # the pair loops are compute-bound and run faster with 512 (docs/performance.md)
    check_cxx_compiler_flag("-mprefer-vector-width=512" PFSPH_HAVE_VECTOR_WIDTH)
    if(PFSPH_HAVE_VECTOR_WIDTH)
      target_compile_options(pfsphstyles PRIVATE -mprefer-vector-width=512)
    endif()
  endif()
endif()

if(PFSPH_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
endif()
if(PFSPH_OPENMP AND OpenMP_CXX_FOUND)
  separate_arguments(_omp_flags NATIVE_COMMAND "${OpenMP_CXX_FLAGS}")
  target_compile_options(pfsphstyles PRIVATE ${_omp_flags})
  if(PFSPH_USE_WHEEL)
    # compiled with OpenMP but not linked to this machine's libgomp: the
    # wheel's lmp carries its own copy (lammps.libs/libgomp-*.so), and the
    # OpenMP calls of the styles bind to it when LAMMPS loads the plugin.
    # So the process has one OpenMP runtime, one thread pool, and the thread
    # count that `package omp N` sets there is the one the styles see.
    message(STATUS "pfsph: OpenMP ${OpenMP_CXX_VERSION} for the /omp styles (runtime: the wheel's libgomp)")
  else()
    target_link_libraries(pfsphstyles PRIVATE OpenMP::OpenMP_CXX)
    message(STATUS "pfsph: OpenMP ${OpenMP_CXX_VERSION} for the /omp styles")
  endif()
else()
  message(STATUS "pfsph: no OpenMP; pair pfsph/omp and fix pfsph/density/omp run on one thread")
endif()

if(PFSPH_USE_WHEEL)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  if(NOT LAMMPS_WHEEL_DIR)
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
        "import importlib.util, os; s = importlib.util.find_spec('lammps'); print(os.path.dirname(s.origin))"
      OUTPUT_VARIABLE LAMMPS_WHEEL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0 OR NOT LAMMPS_WHEEL_DIR)
      message(FATAL_ERROR "pfsph: no `lammps` Python package found by ${Python3_EXECUTABLE}; "
        "pip install lammps==2025.7.22.4.0 mpich, or use -DPFSPH_USE_WHEEL=OFF with an installed LAMMPS")
    endif()
  endif()
  # the wheel's LAMMPS_Targets.cmake resolves its prefix one folder too high,
  # so the wheel is used directly instead of through find_package
  set(_lmp_inc "${LAMMPS_WHEEL_DIR}/include/lammps")
  if(NOT EXISTS "${_lmp_inc}/lammps.h")
    message(FATAL_ERROR "pfsph: ${_lmp_inc}/lammps.h not found: is ${LAMMPS_WHEEL_DIR} the lammps wheel?")
  endif()
  file(STRINGS "${LAMMPS_WHEEL_DIR}/cmake/LAMMPS/LAMMPSConfigVersion.cmake" _vline
    REGEX "set\\(PACKAGE_VERSION \"")
  string(REGEX MATCH "[0-9][0-9.]*" _lmp_numeric "${_vline}")
  # MPI headers of the mpich wheel (the wheel is built against MPICH; Debian's
  # Open MPI headers would give an "Invalid communicator" abort at run time)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import importlib.metadata as m; print([str(p.locate().resolve().parent) for p in m.files('mpich') if p.name == 'mpi.h'][0])"
    OUTPUT_VARIABLE _mpi_inc OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0 OR NOT EXISTS "${_mpi_inc}/mpi.h")
    message(FATAL_ERROR "pfsph: mpi.h of the PyPI mpich package not found (pip install mpich)")
  endif()
  target_include_directories(pfsphstyles PRIVATE "${_lmp_inc}" "${_mpi_inc}")
  target_compile_definitions(pfsphstyles PRIVATE LAMMPS_SMALLBIG)
  # symbols of liblammps and libmpi come from the lmp process that loads the plugin
  message(STATUS "pfsph: LAMMPS wheel ${LAMMPS_WHEEL_DIR} (version ${_lmp_numeric}), MPI headers ${_mpi_inc}")
else()
  find_package(LAMMPS REQUIRED)
  set(_lmp_numeric "${LAMMPS_VERSION}")
  # the styles only (the loader must not pull a liblammps into another LAMMPS)
  target_link_libraries(pfsphstyles PRIVATE LAMMPS::lammps)
  get_target_property(_lmp_incs LAMMPS::lammps INTERFACE_INCLUDE_DIRECTORIES)
  set(_have_fmt OFF)
  foreach(_d IN LISTS _lmp_incs)
    if(EXISTS "${_d}/lammps/lammps.h")
      target_include_directories(pfsphstyles PRIVATE "${_d}/lammps")
      set(_d "${_d}/lammps")
    endif()
    if(EXISTS "${_d}/fmt/format.h")
      set(_have_fmt ON)
    endif()
  endforeach()
  # installs of LAMMPS before 2023 (e.g. 29 Sep 2021) lack the bundled fmt
  # headers that utils.h includes: take them from the LAMMPS source tree
  if(NOT _have_fmt)
    if(NOT EXISTS "${PFSPH_LAMMPS_SOURCE_DIR}/src/fmt/format.h")
      message(FATAL_ERROR "pfsph: the installed LAMMPS (${LAMMPS_DIR}) has no fmt/format.h "
        "(LAMMPS ${_lmp_numeric} does not install it); give the LAMMPS source tree it was "
        "built from: -DPFSPH_LAMMPS_SOURCE_DIR=<lammps> (the folder with src/ and cmake/)")
    endif()
    # after the install's own include folder, so only fmt/ comes from here
    target_include_directories(pfsphstyles PRIVATE "${PFSPH_LAMMPS_SOURCE_DIR}/src")
  endif()
  message(STATUS "pfsph: installed LAMMPS ${LAMMPS_DIR} (version ${_lmp_numeric})")
endif()

pfsph_lammps_version("${_lmp_numeric}" PFSPH_LAMMPS_VERSION PFSPH_LAMMPS_VERSION_NUMBER)
target_compile_definitions(pfsphplugin PRIVATE PFSPH_LAMMPS_VERSION="${PFSPH_LAMMPS_VERSION}"
  PFSPH_LAMMPS_VERSION_NUMBER=${PFSPH_LAMMPS_VERSION_NUMBER})
target_compile_definitions(pfsphstyles PRIVATE PFSPH_LAMMPS_VERSION="${PFSPH_LAMMPS_VERSION}"
  PFSPH_LAMMPS_VERSION_NUMBER=${PFSPH_LAMMPS_VERSION_NUMBER})
message(STATUS "pfsph: plugin built for LAMMPS version '${PFSPH_LAMMPS_VERSION}' (${PFSPH_LAMMPS_VERSION_NUMBER})")

install(TARGETS pfsphplugin pfsphstyles LIBRARY DESTINATION ${PFSPH_INSTALL_DIR})
# the compiler and flags the styles were built with, beside them: pfsph bench prints them with its ratios
string(TOUPPER "${CMAKE_BUILD_TYPE}" _pfsph_build_type)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pfsph_build_flags.txt CONTENT
"compiler: ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}
build type: ${CMAKE_BUILD_TYPE}
flags: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_pfsph_build_type}} $<JOIN:$<TARGET_PROPERTY:pfsphstyles,COMPILE_OPTIONS>, >
")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pfsph_build_flags.txt DESTINATION ${PFSPH_INSTALL_DIR})

# pip install: the input decks travel with the Python package (pfsph/inputs)
if(SKBUILD)
  install(DIRECTORY inputs/ DESTINATION inputs FILES_MATCHING PATTERN "*.lmp")
endif()
