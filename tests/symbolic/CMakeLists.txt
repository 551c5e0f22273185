# Symbolic engine tests. The emission tests compile generated code: a small
# generator (kernel_gen.cc) emits the test kernels at build time, twice (the
# second time in a different construction order), into gen/ and gen_shuffled/;
# gen/*.cc and a template instantiation are compiled as plain C++17 without
# exceptions or RTTI, and kernel_test.cc runs them against the interpreter.
add_executable(symbolic_kernel_gen kernel_gen.cc test_kernels.cc)
target_link_libraries(symbolic_kernel_gen PRIVATE bipedgen::symbolic)
bipedgen_target(symbolic_kernel_gen)

set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_shuffled ${CMAKE_CURRENT_BINARY_DIR}/gen_shuffled)
set(gen_names kernel_math.h sym_test_trig.h sym_test_trig.cc sym_test_trig.json
  sym_test_mech.h sym_test_mech.cc sym_test_mech.json sym_test_mech_t.h sym_test_mech_t.json)
list(TRANSFORM gen_names PREPEND ${gen}/ OUTPUT_VARIABLE gen_files)
list(TRANSFORM gen_names PREPEND ${gen_shuffled}/ OUTPUT_VARIABLE gen_shuffled_files)
add_custom_command(OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND symbolic_kernel_gen ${gen}
  DEPENDS symbolic_kernel_gen
  COMMENT "Emitting symbolic test kernels"
  VERBATIM)
add_custom_command(OUTPUT ${gen_shuffled_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_shuffled}
  COMMAND symbolic_kernel_gen ${gen_shuffled} --shuffled
  DEPENDS symbolic_kernel_gen
  COMMENT "Emitting symbolic test kernels in shuffled construction order"
  VERBATIM)
add_custom_target(symbolic_gen_files DEPENDS ${gen_files} ${gen_shuffled_files})

add_library(symbolic_gen_kernels STATIC
  ${gen}/sym_test_trig.cc ${gen}/sym_test_mech.cc template_instances.cc)
add_dependencies(symbolic_gen_kernels symbolic_gen_files)
set_target_properties(symbolic_gen_kernels PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
target_include_directories(symbolic_gen_kernels PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(symbolic_gen_kernels PRIVATE
  -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror)

bipedgen_add_test(symbolic_tests
  SOURCES expr_test.cc graph_test.cc differentiate_test.cc kernel_test.cc solve_test.cc print_test.cc test_kernels.cc
  LIBS bipedgen::symbolic symbolic_gen_kernels)
add_dependencies(symbolic_tests symbolic_gen_files)
target_compile_definitions(symbolic_tests PRIVATE
  SYMBOLIC_GEN_DIR="${gen}" SYMBOLIC_GEN_SHUFFLED_DIR="${gen_shuffled}")
