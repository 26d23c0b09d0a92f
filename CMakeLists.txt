cmake_minimum_required(VERSION 3.25)
project(addedmass VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Added-mass force in dry granular matter: theory, DEM and comparison")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADDEDMASS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADDEDMASS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ADDEDMASS_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
option(ADDEDMASS_BUILD_PYTHON "Build the Python package (pybind11), where pybind11 and Debian's python3 are found" ON)
# The DEM kernel gains ~1.3x from the host's vector units (AVX-512/FMA here); the library
# then runs only on CPUs like the build machine's. Off for a portable build. Only dem/ is
# built so: the theory's results stay those of portable double arithmetic.
option(ADDEDMASS_NATIVE "Compile the DEM engine for the build machine's CPU (-march=native)" ON)

include(GNUInstallDirs)

# The Python package links the libraries into a shared module: they are compiled
# position-independent, without semantic interposition so that calls within them inline
# as in a plain build.
if(ADDEDMASS_BUILD_PYTHON)
  # Debian's own python3 (its numpy, pandas, pybind11), not the first one on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "addedmass: pybind11 or python3-dev not found; the Python package is not built")
    set(ADDEDMASS_BUILD_PYTHON OFF)
  else()
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

# Every dependency is a Debian package (see scripts/dev.sh).
find_package(GSL REQUIRED)
find_package(Boost 1.74 REQUIRED)            # Math and Multiprecision are header-only
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Warnings for our own targets only; third-party headers come in as SYSTEM.
add_library(addedmass_warnings INTERFACE)
target_compile_options(addedmass_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(core)
add_subdirectory(theory)
add_subdirectory(model)
add_subdirectory(dem)
add_subdirectory(lammps)
add_subdirectory(compare)
add_subdirectory(app)

if(ADDEDMASS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ADDEDMASS_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(ADDEDMASS_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(ADDEDMASS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# What an installed user needs to run the README's examples: the scenes, the notebooks, the
# docs and the README, under share/addedmass.
set(ADDEDMASS_SHARE ${CMAKE_INSTALL_DATADIR}/addedmass)
install(DIRECTORY scenes/ DESTINATION ${ADDEDMASS_SHARE}/scenes)
install(DIRECTORY examples/ DESTINATION ${ADDEDMASS_SHARE}/examples FILES_MATCHING PATTERN "*.ipynb")
install(DIRECTORY docs/ DESTINATION ${ADDEDMASS_SHARE}/docs)
install(FILES README.md DESTINATION ${ADDEDMASS_SHARE})

# An exported package, so that another project can find_package(addedmass).
include(CMakePackageConfigHelpers)
install(EXPORT addedmassTargets NAMESPACE addedmass::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/addedmass)
configure_package_config_file(cmake/addedmassConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/addedmassConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/addedmass)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/addedmassConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/addedmassConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/addedmassConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/addedmass)
