# With the default threads, run the tests one at a time: two OpenMP processes of two spinning
# threads each, sharing two cores, slow each other down tens of times on a virtual machine.
# scripts/test.sh runs two at a time with OMP_NUM_THREADS=1 and OMP_WAIT_POLICY=passive (the
# release-ci and asan presets): the tests that compare thread counts set their own, and their idle
# threads sleep (91 s against 164 s one at a time for the Release tests without the whole runs;
# 58 s against 118 s for the sanitizer build's).
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB TAMP_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(tamp_unit_tests ${TAMP_UNIT_TESTS})
target_link_libraries(tamp_unit_tests PRIVATE tamp_lib GTest::gtest_main)
target_include_directories(tamp_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(tamp_unit_tests PRIVATE ${TAMP_WARNINGS})
target_compile_definitions(tamp_unit_tests PRIVATE TAMP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(tamp_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

file(GLOB TAMP_SYSTEM_TESTS CONFIGURE_DEPENDS system/*.cpp)
add_executable(tamp_system_tests ${TAMP_SYSTEM_TESTS})
target_link_libraries(tamp_system_tests PRIVATE tamp_lib GTest::gtest_main)
target_include_directories(tamp_system_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(tamp_system_tests PRIVATE ${TAMP_WARNINGS})
target_compile_definitions(tamp_system_tests PRIVATE TAMP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                     TAMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Suites named *Slow repeat whole runs (one effect over several settings or thread counts): Release only,
# as the sanitizer build covers the same code in the other system tests.
# The test sources compile in batches (a unity build: GoogleTest's and the engine's headers parsed
# once per batch, not once per source; the sanitizer build's tests in 70 % of the time). Every
# build does it, so that a name two test sources share fails in the first local build, not only
# in CI's: each source's code is in a namespace of its own (tamp_tests::<folder>_<source>).
set_target_properties(tamp_unit_tests tamp_system_tests PROPERTIES UNITY_BUILD ON)
gtest_discover_tests(tamp_system_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow.*"
                     PROPERTIES LABELS system)
gtest_discover_tests(tamp_system_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow.*"
                     PROPERTIES LABELS slow)

# The command line as a user meets it: bad input, output files read back by VTK's own reader,
# determinism across thread counts.
set(TAMP_PY /usr/bin/python3)
foreach(t cli_errors outputs checkpoint)
  add_test(NAME python.${t}
           COMMAND ${TAMP_PY} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${t}.py $<TARGET_FILE:tamp>
                   ${CMAKE_CURRENT_BINARY_DIR}/py_${t})
  set_tests_properties(python.${t} PROPERTIES LABELS cli TIMEOUT 900)
endforeach()
# Six runs of the small die: Release only (the sanitizer build covers checkpoints in
# tests/system/checkpoint_test.cpp). The outputs' run and its figures too: the sanitizer build
# writes the same files in the system tests' whole runs (tests/system/die_compaction_test.cpp).
set_tests_properties(python.checkpoint python.outputs PROPERTIES LABELS "cli;slow")
# The broken case files: Release only too (30 s under the sanitizers, for CI time). The parser runs
# under AddressSanitizer and UBSan in the fuzzer (scripts/fuzz.sh), on far more inputs.
set_tests_properties(python.cli_errors PROPERTIES LABELS "cli;slow")

# Every example is run as a smoke test (Release only: they are full runs). The label whole_run
# marks runs that leave the thread count to OMP_NUM_THREADS: CI (scripts/test.sh) runs them two at
# a time with one thread each, which takes 30 % less time than one at a time with two threads
# (fill, output and the small beds' steps do not split over threads). The results are the same bits
# for any thread count. COST orders the longest first, so that no long run is left to run alone.
file(GLOB TAMP_EXAMPLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.toml)
foreach(example ${TAMP_EXAMPLES})
  get_filename_component(name ${example} NAME_WE)
  add_test(NAME example.${name}
           COMMAND tamp run ${example} --force --quiet --output ${CMAKE_CURRENT_BINARY_DIR}/examples/${name})
  set_tests_properties(example.${name} PROPERTIES LABELS "slow;example;whole_run" TIMEOUT 900
                                                  FIXTURES_SETUP example_runs)
endforeach()
# Every law's example was stable to its highest pressure (reads the outputs of the runs above).
add_test(NAME python.law_examples
         COMMAND ${TAMP_PY} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_law_examples.py
                 ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/examples)
set_tests_properties(python.law_examples PROPERTIES LABELS "slow;example;whole_run"
                                                    FIXTURES_REQUIRED example_runs)
# The workflow examples show their physics: ejection, a diametral failure, a rising flow function.
add_test(NAME python.workflow_examples
         COMMAND ${TAMP_PY} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_workflow_examples.py
                 ${CMAKE_CURRENT_BINARY_DIR}/examples)
set_tests_properties(python.workflow_examples PROPERTIES LABELS "slow;example;whole_run"
                                                         FIXTURES_REQUIRED example_runs)

# Each seed paper's trend, in the reduced versions of examples/seeds/ (docs/validation.md):
# Release only, whole runs. Seeds 001 and 003 (about a minute each on one thread) are tests
# of their own so that they run beside the others.
add_test(NAME seeds.reduced
         COMMAND ${TAMP_PY} ${PROJECT_SOURCE_DIR}/examples/seeds/validate.py $<TARGET_FILE:tamp>
                 ${CMAKE_CURRENT_BINARY_DIR}/seeds --reduced --seed 000 --seed 002 --seed 004)
add_test(NAME seeds.reduced_003
         COMMAND ${TAMP_PY} ${PROJECT_SOURCE_DIR}/examples/seeds/validate.py $<TARGET_FILE:tamp>
                 ${CMAKE_CURRENT_BINARY_DIR}/seeds_003 --reduced --seed 003)
add_test(NAME seeds.reduced_001
         COMMAND ${TAMP_PY} ${PROJECT_SOURCE_DIR}/examples/seeds/validate.py $<TARGET_FILE:tamp>
                 ${CMAKE_CURRENT_BINARY_DIR}/seeds_001 --reduced --seed 001)
set_tests_properties(seeds.reduced seeds.reduced_001 seeds.reduced_003
                     PROPERTIES LABELS "slow;seeds;whole_run" TIMEOUT 900 COST 60)
set_tests_properties(example.flow_function PROPERTIES COST 60)
