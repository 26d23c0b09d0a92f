# Speed is measured here, not in unit tests. `theory_bench` prints the ratio of auto to a
# plain 2-node Gauss-Laguerre rule measured in the same run.
add_executable(theory_bench theory_bench.cpp)
target_link_libraries(theory_bench PRIVATE addedmass::theory benchmark::benchmark addedmass_warnings)

# A smoke run, so that a broken benchmark fails CI; the numbers come from a real run.
add_test(NAME theory_bench_runs COMMAND theory_bench --benchmark_min_time=0.001 --benchmark_filter=Plain|ClosedForm|auto)
set_tests_properties(theory_bench_runs PROPERTIES LABELS bench)

# The DEM engine's benchmark on a small generated bed: it fails if the vectorised and the
# scalar path end in different states (it compares them bit for bit every run).
add_test(NAME dem_bench_runs COMMAND addedmass dem bench --grains 2000 --steps 1500 --rounds 1 --threads 2 --json)
set_tests_properties(dem_bench_runs PROPERTIES LABELS bench)
