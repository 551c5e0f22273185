# Google Benchmark programs; their figures are in docs/benchmarks.md with the
# commands that made them.

# The benchmark's kernels (Core and Full, docs/benchmarks.md) are not the
# product's: the built bipedgen-derive emits them here, in the build tree,
# as <bipedgen/bench_kernels/...>, beside generated/'s bipedgen::kernels.
set(BIPEDGEN_BENCH_KERNELS_DIR ${CMAKE_CURRENT_BINARY_DIR}/include/bipedgen/bench_kernels)
set(_bench_kernel_files bench_kernels.h kernel_math.h)
set(_bench_kernel_cc)
foreach(_k IN ITEMS core_left full_left core_right full_right)
  list(APPEND _bench_kernel_files ${_k}.h ${_k}.cc ${_k}.manifest.json)
  list(APPEND _bench_kernel_cc ${BIPEDGEN_BENCH_KERNELS_DIR}/${_k}.cc)
endforeach()
list(TRANSFORM _bench_kernel_files PREPEND ${BIPEDGEN_BENCH_KERNELS_DIR}/ OUTPUT_VARIABLE _bench_kernel_outputs)
add_custom_command(OUTPUT ${_bench_kernel_outputs}
  COMMAND $<TARGET_FILE:bipedgen-derive> --robot ${PROJECT_SOURCE_DIR}/robots/trojnacki2011.urdf --bench-kernels
          --out ${BIPEDGEN_BENCH_KERNELS_DIR} -q
  DEPENDS bipedgen-derive ${PROJECT_SOURCE_DIR}/robots/trojnacki2011.urdf
          ${PROJECT_SOURCE_DIR}/robots/trojnacki2011.roles.json
  COMMENT "bipedgen-derive --bench-kernels: the benchmark's Core and Full kernels" VERBATIM)
add_library(bipedgen_bench_kernels STATIC ${_bench_kernel_cc} ${BIPEDGEN_BENCH_KERNELS_DIR}/bench_kernels.h)
target_include_directories(bipedgen_bench_kernels PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/include)
# bench_kernels.h has the outputs; the parameters are biped_kernels.h's.
target_link_libraries(bipedgen_bench_kernels PUBLIC bipedgen::kernels)
target_compile_features(bipedgen_bench_kernels PUBLIC cxx_std_17)
bipedgen_target(bipedgen_bench_kernels)
add_executable(derive_bench derive_bench.cc)
target_link_libraries(derive_bench PRIVATE bipedgen::derive bipedgen::model benchmark::benchmark)
target_compile_definitions(derive_bench PRIVATE BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bipedgen_target(derive_bench)

# The expression engine alone (derive/symbolic): build, schedule, emit, print,
# zero test and a cold first use, over chains of growing length.
add_executable(symbolic_bench symbolic_bench.cc)
target_link_libraries(symbolic_bench PRIVATE bipedgen::symbolic benchmark::benchmark)
bipedgen_target(symbolic_bench)

add_executable(runtime_bench runtime_bench.cc)
target_link_libraries(runtime_bench PRIVATE bipedgen::runtime benchmark::benchmark)
target_compile_definitions(runtime_bench PRIVATE BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bipedgen_target(runtime_bench)

# Kernels in controllers (issue 8): generated kernels, the hand-written Eigen
# core kernel and the controller tick; with -DBIPEDGEN_ANCHOR_DIR=<dir> (the
# folder bench/run_anchors.sh ran ../shared/anchors in) also the SymPy and GiNaC
# kernels it emitted, and our core and full kernels compiled with the same
# compiler flags as those. Off by default: the normal build never needs them.
add_executable(kernel_bench kernel_bench.cc eigen_reference.cc kernel_sincos.cc)
target_link_libraries(kernel_bench PRIVATE bipedgen::runtime bipedgen_bench_kernels Eigen3::Eigen benchmark::benchmark)
target_include_directories(kernel_bench PRIVATE ${PROJECT_SOURCE_DIR})  # kernel_sincos.cc includes a generated source
bipedgen_target(kernel_bench)
set(BIPEDGEN_ANCHOR_DIR "" CACHE PATH "Folder the anchors ran in (bench/run_anchors.sh); empty: not benchmarked")
set(BIPEDGEN_ANCHOR_CFLAGS "-O2" CACHE STRING "gcc flags for the anchors' kernels and the copies compared with them")
if(BIPEDGEN_ANCHOR_DIR)
  find_program(BIPEDGEN_GCC gcc REQUIRED)
  find_program(BIPEDGEN_GXX g++ REQUIRED)
  separate_arguments(_anchor_flags UNIX_COMMAND "${BIPEDGEN_ANCHOR_CFLAGS}")
  set(_anchor_objs)
  foreach(_a IN ITEMS "sympy_core|sympy/out/kernel_core.c|SYMPY_CORE" "sympy_full|sympy/out/kernel_full.c|SYMPY_FULL"
                      "ginac_core|ginac/out/kernel_ginac.c|GINAC_CORE")
    string(REPLACE "|" ";" _a "${_a}")
    list(GET _a 0 _name)
    list(GET _a 1 _rel)
    list(GET _a 2 _def)
    if(EXISTS ${BIPEDGEN_ANCHOR_DIR}/${_rel})
      set(_o ${CMAKE_CURRENT_BINARY_DIR}/anchor_${_name}.o)
      add_custom_command(OUTPUT ${_o}
        COMMAND ${BIPEDGEN_GCC} ${_anchor_flags} -Dbiped_kernel=bipedgen_anchor_${_name} -c
                ${BIPEDGEN_ANCHOR_DIR}/${_rel} -o ${_o}
        DEPENDS ${BIPEDGEN_ANCHOR_DIR}/${_rel} COMMENT "gcc ${BIPEDGEN_ANCHOR_CFLAGS} ${_rel}" VERBATIM)
      list(APPEND _anchor_objs ${_o})
      target_compile_definitions(kernel_bench PRIVATE BIPEDGEN_HAVE_${_def})
    else()
      message(STATUS "kernel_bench: no ${BIPEDGEN_ANCHOR_DIR}/${_rel}")
    endif()
  endforeach()
  foreach(_k IN ITEMS core_left full_left)
    set(_o ${CMAKE_CURRENT_BINARY_DIR}/${_k}_anchorflags.o)
    add_custom_command(OUTPUT ${_o}
      COMMAND ${BIPEDGEN_GXX} ${_anchor_flags} -std=c++17 -Dkernels=kernels_o2 -c
              ${BIPEDGEN_BENCH_KERNELS_DIR}/${_k}.cc -o ${_o}
      DEPENDS ${_bench_kernel_outputs} COMMENT "g++ ${BIPEDGEN_ANCHOR_CFLAGS} bench_kernels/${_k}.cc"
      VERBATIM)
    list(APPEND _anchor_objs ${_o})
  endforeach()
  target_sources(kernel_bench PRIVATE ${_anchor_objs})
  target_compile_definitions(kernel_bench PRIVATE BIPEDGEN_HAVE_O2_COPIES)
endif()

# The batch kernels against a loop of per-sample calls (issue 21).
add_executable(batch_bench batch_bench.cc)
target_link_libraries(batch_bench PRIVATE bipedgen::kernels)
target_include_directories(batch_bench PRIVATE ${PROJECT_SOURCE_DIR})
bipedgen_target(batch_bench)

# Another robot's kernels: compiled and loaded (app/robot_kernels.h, from the
# build tree's kernel cache, the tests' own), shipped, or interpreted.
add_executable(robot_kernels_bench robot_kernels_bench.cc)
target_link_libraries(robot_kernels_bench PRIVATE bipedgen_app_jobs bipedgen::derive bipedgen_bench_kernels
  benchmark::benchmark)
target_compile_definitions(robot_kernels_bench PRIVATE BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIPEDGEN_BENCH_KERNEL_CACHE="${PROJECT_BINARY_DIR}/kernel_cache")
bipedgen_target(robot_kernels_bench)

# The sway optimization's speed (issue 6).
add_executable(optimize_bench optimize_bench.cc)
target_link_libraries(optimize_bench PRIVATE bipedgen::optimize benchmark::benchmark)
target_compile_definitions(optimize_bench PRIVATE BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bipedgen_target(optimize_bench)

# bipedgen simulate (MuJoCo): the default walk and a walk-long stand.
add_executable(simulate_bench simulate_bench.cc)
target_link_libraries(simulate_bench PRIVATE bipedgen::simulate bipedgen::optimize benchmark::benchmark)
target_include_directories(simulate_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(simulate_bench PRIVATE BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bipedgen_target(simulate_bench)
