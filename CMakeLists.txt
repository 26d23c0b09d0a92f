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
# The DEM kernel gains ~1.3x from the host's vector units (AVX-512/FMA here); the library
# then runs only on CPUs like the build machine's. Off for a portable build. Only dem/ is
# built so: the theory's results stay those of portable double arithmetic.
option(ADDEDMASS_NATIVE "Compile the DEM engine for the build machine's CPU (-march=native)" ON)

include(GNUInstallDirs)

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
add_subdirectory(common)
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
if(ADDEDMASS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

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
