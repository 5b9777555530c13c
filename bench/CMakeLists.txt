find_package(benchmark REQUIRED)
add_executable(tamp_microbench law_kernels.cpp)
target_link_libraries(tamp_microbench PRIVATE tamp_lib benchmark::benchmark)
target_compile_options(tamp_microbench PRIVATE ${TAMP_WARNINGS})
