# libFuzzer targets (clang: the `fuzz` preset) for every reader of outside input. Each has a
# seed corpus in corpus/<name>; `ctest -L fuzz` runs each for a short while, writing what it
# finds into the build tree (a crash leaves its input there: add it to corpus/<name> and
# to the regression test in tests/fuzz/regression_test.cpp).
set(ADDEDMASS_FUZZ_SECONDS 12 CACHE STRING "seconds each fuzz target runs under ctest")
foreach(name scene field_table force_record binary)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE addedmass::theory addedmass::dem addedmass::lammps)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  file(MAKE_DIRECTORY ${work} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  # New inputs go to the first directory (the build tree's), seeds are read from the second.
  add_test(NAME fuzz_${name}
    COMMAND fuzz_${name} -max_total_time=${ADDEDMASS_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=4096
            -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}-
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
