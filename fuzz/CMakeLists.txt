# The case-file fuzzer (clang only): cmake --preset fuzz && cmake --build --preset fuzz, then
# build/fuzz/fuzz/case_file_fuzzer fuzz/corpus -max_total_time=60  (scripts/fuzz.sh does this).
add_executable(case_file_fuzzer case_file_fuzzer.cpp)
target_link_libraries(case_file_fuzzer PRIVATE tamp_lib)
target_compile_options(case_file_fuzzer PRIVATE ${TAMP_WARNINGS} -fsanitize=fuzzer)
target_link_options(case_file_fuzzer PRIVATE -fsanitize=fuzzer)
