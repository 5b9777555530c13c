# The case-file fuzzer (clang only): cmake --preset fuzz && cmake --build --preset fuzz, then
# build/fuzz/fuzz/case_file_fuzzer fuzz/corpus -max_total_time=60  (scripts/fuzz.sh does this).
# It is built from the parser's own sources, not the whole library: with coverage instrumentation
# and the sanitizers, compiling the engine too would double the CI time of this build for code the
# fuzzer never reaches.
set(TAMP_PARSER_SOURCES
    io/case_file.cpp io/case_overrides.cpp io/contact_table_reader.cpp io/packing_file.cpp
    io/table_reader.cpp powder/size_distribution.cpp powder/clump.cpp core/units.cpp
    core/table1d.cpp core/diagnostics.cpp)
list(TRANSFORM TAMP_PARSER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/src/)
add_executable(case_file_fuzzer case_file_fuzzer.cpp ${TAMP_PARSER_SOURCES})
target_include_directories(case_file_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_include_directories(case_file_fuzzer SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(case_file_fuzzer PRIVATE OpenMP::OpenMP_CXX fmt::fmt PkgConfig::TOMLPP)
target_compile_options(case_file_fuzzer PRIVATE ${TAMP_WARNINGS} -fsanitize=fuzzer)
target_link_options(case_file_fuzzer PRIVATE -fsanitize=fuzzer)
