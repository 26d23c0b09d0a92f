include(GoogleTest)

# What the suites share: the small test scenes (test_scenes.hpp), each written once.
add_library(addedmass_test_support INTERFACE)
target_include_directories(addedmass_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)

add_executable(core_tests core/seal_test.cpp core/format_test.cpp)
target_link_libraries(core_tests PRIVATE addedmass::core GTest::gtest_main addedmass_warnings)
gtest_discover_tests(core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(theory_tests
  theory/closed_form_test.cpp
  theory/quadrature_test.cpp
  theory/field_table_test.cpp
  theory/inverse_test.cpp
  theory/drag_test.cpp
  theory/response_test.cpp)
target_link_libraries(theory_tests PRIVATE addedmass::theory GTest::gtest_main addedmass_warnings)
gtest_discover_tests(theory_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(model_tests
  model/scene_test.cpp
  model/summary_test.cpp
  model/program_test.cpp
  model/sphere_law_test.cpp)
target_link_libraries(model_tests PRIVATE addedmass::model addedmass_test_support GTest::gtest_main addedmass_warnings)
target_compile_definitions(model_tests PRIVATE ADDEDMASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(model_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(dem_tests
  dem/collision_test.cpp
  dem/law_test.cpp
  dem/engine_test.cpp
  dem/engine3d_test.cpp
  dem/friction_test.cpp
  dem/friction_run_test.cpp
  dem/run3d_test.cpp
  dem/bench_test.cpp)
target_link_libraries(dem_tests PRIVATE addedmass::dem addedmass_test_support GTest::gtest_main addedmass_warnings)
gtest_discover_tests(dem_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The engine's fingerprint from the library as built, and from the engine built again for
# AVX2 (x86-64-v3, four lanes): Engine.AnAvx2BuildGivesTheSameBits compares them.
add_executable(engine_fingerprint dem/width_fingerprint.cpp)
target_link_libraries(engine_fingerprint PRIVATE addedmass::dem)
add_dependencies(dem_tests engine_fingerprint)
target_compile_definitions(dem_tests PRIVATE ADDEDMASS_FINGERPRINT="$<TARGET_FILE:engine_fingerprint>" ADDEDMASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Only where the engine is built for this CPU: a portable build has no FMA, and its bits
# differ from an AVX2 build's by design (the test would skip). The sanitizer builds leave
# it out: a question of bits, not of memory, and a second build of the engine's largest
# source.
option(ADDEDMASS_AVX2_FINGERPRINT "Build the engine again for AVX2 for Engine.AnAvx2BuildGivesTheSameBits" ON)
if(ADDEDMASS_AVX2_FINGERPRINT AND ADDEDMASS_NATIVE AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  find_package(OpenMP REQUIRED)
  add_executable(engine_fingerprint_avx2 dem/width_fingerprint.cpp ${PROJECT_SOURCE_DIR}/dem/src/engine.cpp
)
  target_include_directories(engine_fingerprint_avx2 PRIVATE ${PROJECT_SOURCE_DIR}/dem/include)
  target_link_libraries(engine_fingerprint_avx2 PRIVATE addedmass::core addedmass::theory addedmass::model OpenMP::OpenMP_CXX)
  # The flags dem/CMakeLists.txt gives engine.cpp, for another CPU.
  target_compile_options(engine_fingerprint_avx2 PRIVATE -march=x86-64-v3 -fno-math-errno -ffp-contract=off
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_dependencies(dem_tests engine_fingerprint_avx2)
  target_compile_definitions(dem_tests PRIVATE ADDEDMASS_FINGERPRINT_AVX2="$<TARGET_FILE:engine_fingerprint_avx2>")
endif()

# The command line as a user runs it: exit statuses, stdout, files.
add_executable(cli_tests cli/cli_test.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json addedmass_warnings)
target_compile_definitions(cli_tests PRIVATE ADDEDMASS_EXE="$<TARGET_FILE:addedmass>" ADDEDMASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests addedmass)
gtest_discover_tests(cli_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Another project finds the installed package and links addedmass::theory.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install_and_consume PROPERTIES LABELS install TIMEOUT 300)

add_executable(compare_tests
  compare/statistics_test.cpp
  compare/analysis_test.cpp
  compare/sweep_test.cpp
  compare/field_test.cpp
  compare/bed_profile_test.cpp
  compare/tiled_bed_test.cpp)
target_link_libraries(compare_tests PRIVATE addedmass::compare GTest::gtest_main nlohmann_json::nlohmann_json addedmass_warnings)
target_compile_definitions(compare_tests PRIVATE ADDEDMASS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADDEDMASS_EXE="$<TARGET_FILE:addedmass>")
add_dependencies(compare_tests addedmass)
gtest_discover_tests(compare_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The LAMMPS deck; the two-engine tests run where `lmp` is installed (.ci/run installs it).
add_executable(lammps_tests lammps/deck_test.cpp)
target_link_libraries(lammps_tests PRIVATE addedmass::lammps addedmass::compare GTest::gtest_main nlohmann_json::nlohmann_json addedmass_warnings)
gtest_discover_tests(lammps_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The fuzz corpora (seeds and regressions) through the fuzz targets' code, in every build.
add_executable(fuzz_regression_tests fuzz/regression_test.cpp fuzz/fuzz_scene.cpp fuzz/fuzz_field_table.cpp
               fuzz/fuzz_force_record.cpp fuzz/fuzz_binary.cpp)
foreach(name scene field_table force_record binary)
  set_source_files_properties(fuzz/fuzz_${name}.cpp PROPERTIES COMPILE_DEFINITIONS ADDEDMASS_FUZZ_ENTRY=fuzz_${name}_entry)
endforeach()
target_include_directories(fuzz_regression_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
target_compile_definitions(fuzz_regression_tests PRIVATE ADDEDMASS_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
target_link_libraries(fuzz_regression_tests PRIVATE addedmass::theory addedmass::dem addedmass::lammps GTest::gtest_main)
gtest_discover_tests(fuzz_regression_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Runs and sweeps killed with SIGKILL at random moments and resumed.
add_executable(kill_tests cli/kill_test.cpp)
target_link_libraries(kill_tests PRIVATE addedmass::dem GTest::gtest_main addedmass_warnings)
target_compile_definitions(kill_tests PRIVATE ADDEDMASS_EXE="$<TARGET_FILE:addedmass>")
add_dependencies(kill_tests addedmass)
gtest_discover_tests(kill_tests PROPERTIES LABELS kill DISCOVERY_TIMEOUT 60)

# Stiff and extreme scenes: run stably or refused before they start (README "Robustness").
add_executable(extreme_tests dem/extreme_test.cpp)
target_link_libraries(extreme_tests PRIVATE addedmass::dem addedmass_test_support GTest::gtest_main addedmass_warnings)
gtest_discover_tests(extreme_tests PROPERTIES LABELS extreme DISCOVERY_TIMEOUT 60)
