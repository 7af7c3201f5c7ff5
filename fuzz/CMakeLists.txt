# The loader's libFuzzer target (clang only): scripts/fuzz.sh builds and runs it.
add_executable(cohort_scenario_fuzz scenario_loader_fuzz.cpp)
target_link_libraries(cohort_scenario_fuzz PRIVATE cohort::cohort cohort_options)
target_compile_options(cohort_scenario_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(cohort_scenario_fuzz PRIVATE -fsanitize=fuzzer)
