# addedmass::dem: the 2D DEM engine of the paper's experiment: the engine, the bed's
# preparation, the run. Depends on model (what a run is) and theory; not on compare.
find_package(OpenMP REQUIRED)
add_library(addedmass_dem
  src/engine.cpp
  src/bed.cpp
  src/bed_checkpoint.cpp
  src/run.cpp
  src/checkpoint.cpp
  src/progress.cpp
  src/vtk.cpp
  src/bench.cpp
  src/field.cpp)
add_library(addedmass::dem ALIAS addedmass_dem)
set_target_properties(addedmass_dem PROPERTIES EXPORT_NAME dem OUTPUT_NAME addedmass_dem)
target_include_directories(addedmass_dem PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(addedmass_dem PUBLIC cxx_std_20)
target_link_libraries(addedmass_dem
  PUBLIC addedmass::core addedmass::theory addedmass::model nlohmann_json::nlohmann_json
  PRIVATE OpenMP::OpenMP_CXX $<BUILD_INTERFACE:addedmass_warnings>)
if(ADDEDMASS_NATIVE)
  target_compile_options(addedmass_dem PRIVATE -march=native)
endif()
# sqrt need not set errno (nothing reads it): the root is then one instruction, without a
# branch to the library for negative arguments.
target_compile_options(addedmass_dem PRIVATE -fno-math-errno)
# No contraction of a * b + c by the compiler in the engine: the kernel fuses where it says
# so, and the vectorised pass and the scalar path then round alike (see engine.hpp).
# GCC 12's own AVX-512 intrinsics draw -Wmaybe-uninitialized from their _mm512_undefined
# placeholders (GCC bug 105593, fixed in 13): silenced for this file.
# Under clang, libstdc++ 12's <experimental/simd> gets the AVX-512 bitmask lanes wrong: a
# masked assignment (where(m, v) = a) leaves v as it was (clang 14, Debian 12's libstdc++;
# built so, the engine's grains fly apart and 40 of the unit tests fail). Clang builds the
# engine for AVX2 at most (four lanes: tests/dem/width_fingerprint.cpp gives the bits of
# GCC's eight), and engine.cpp refuses the combination should other flags bring it back.
set_source_files_properties(src/engine.cpp PROPERTIES COMPILE_OPTIONS
  "-ffp-contract=off;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>;$<$<CXX_COMPILER_ID:Clang>:-mno-avx512f>")
install(TARGETS addedmass_dem EXPORT addedmassTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
