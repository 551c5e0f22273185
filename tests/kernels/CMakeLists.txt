# The compiled kernels of generated/ against the derivation they come from,
# their outputs over the gait and at the boundaries, the Newton-Euler
# residuals, and generated/'s freshness (tests/controller builds it as plain
# C++17 without exceptions or RTTI).
bipedgen_add_test(kernels_tests
  SOURCES kernel_harness.cc kernels_vs_interpreter_test.cc finite_outputs_test.cc newton_euler_test.cc
          freshness_test.cc
  LIBS bipedgen::kernels bipedgen::derive bipedgen::runtime bipedgen::model)

# The benchmark's kernels (Core and Full), which the bench build emits into its
# build tree (bench/CMakeLists.txt): against the derivation, against Balance,
# and their batch entry points.
if(BIPEDGEN_BUILD_BENCH)
  bipedgen_add_test(bench_kernels_tests
    SOURCES kernel_harness.cc bench_kernels_test.cc
    LIBS bipedgen_bench_kernels bipedgen::kernels bipedgen::derive bipedgen::runtime bipedgen::model)
endif()

# The kernels' own sin and cos, reached by compiling a generated source into
# the test (so without bipedgen::kernels, which defines the same kernel).
bipedgen_add_test(kernel_sincos_tests SOURCES kernel_sincos_test.cc LIBS)
target_include_directories(kernel_sincos_tests PRIVATE $<TARGET_PROPERTY:bipedgen_kernels,INTERFACE_INCLUDE_DIRECTORIES>)
bipedgen_add_test(kernel_sincos_fast_math_tests SOURCES kernel_sincos_fast_math_test.cc LIBS)
target_include_directories(kernel_sincos_fast_math_tests PRIVATE $<TARGET_PROPERTY:bipedgen_kernels,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(kernel_sincos_fast_math_tests PRIVATE -ffast-math)

# generated/ is what `bipedgen derive` gives for the default robot (exit 4 when stale).
add_test(NAME generated_is_fresh
  COMMAND $<TARGET_FILE:bipedgen> derive --check --out ${PROJECT_SOURCE_DIR}/generated -q)

# The batch kernels (NameBatch) against the per-sample ones, bit for bit.
bipedgen_add_test(kernel_batch_tests SOURCES batch_test.cc LIBS bipedgen::kernels)
