# Google Benchmark programs; their figures are in docs/benchmarks.md with the
# commands that made them.
add_executable(derive_bench derive_bench.cc)
target_link_libraries(derive_bench PRIVATE bipedgen::derive bipedgen::model benchmark::benchmark)
target_compile_definitions(derive_bench PRIVATE BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bipedgen_target(derive_bench)

add_executable(runtime_bench runtime_bench.cc)
target_link_libraries(runtime_bench PRIVATE bipedgen::runtime benchmark::benchmark)
target_compile_definitions(runtime_bench PRIVATE BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bipedgen_target(runtime_bench)
