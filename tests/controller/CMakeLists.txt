# The controller-facing side: the tick API against Analyze, the
# counting-allocator proof, the Eigen yardstick against BalanceLeft, the kernels
# built as firmware would (C++17, no exceptions, no RTTI; double and float)
# with their stack use, and the installed package used by examples/controller.

# ---- the kernels as C++17 without exceptions or RTTI, in double (generated/)
# and in float (emitted by bipedgen-derive --scalar float at build time).
set(_strict -Wall -Wextra -Wpedantic -Werror -fno-exceptions -fno-rtti)
file(GLOB _gen_cc CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*.cc)
file(GLOB _gen_h CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*.h)

# The float kernels: bipedgen-derive --scalar float into the build tree (the
# same kernels as generated/, emitted in float: docs/controller.md). The files
# are named as generated/'s, so the globs above give the outputs.
set(_float_root ${CMAKE_CURRENT_BINARY_DIR}/float_kernels)
set(_float_dir ${_float_root}/float)
set(_float_outputs)
set(_float_cc)
foreach(_f IN LISTS _gen_cc _gen_h)
  get_filename_component(_name ${_f} NAME)
  list(APPEND _float_outputs ${_float_dir}/${_name})
  if(_name MATCHES "\\.cc$")
    list(APPEND _float_cc ${_float_dir}/${_name})
    string(REGEX REPLACE "\\.cc$" ".manifest.json" _manifest ${_name})
    list(APPEND _float_outputs ${_float_dir}/${_manifest})
  endif()
endforeach()
set(_robot ${PROJECT_SOURCE_DIR}/robots/trojnacki2011.urdf)
add_custom_command(OUTPUT ${_float_outputs}
  COMMAND $<TARGET_FILE:bipedgen-derive> -q --robot ${_robot} --scalar float --out ${_float_dir}
  DEPENDS bipedgen-derive ${_robot} ${PROJECT_SOURCE_DIR}/robots/trojnacki2011.roles.json
  COMMENT "Emitting the float kernels (bipedgen-derive --scalar float)"
  VERBATIM)
add_custom_target(kernels_float_sources DEPENDS ${_float_outputs})
add_library(kernels_cxx17_float STATIC ${_float_cc})
add_dependencies(kernels_cxx17_float kernels_float_sources)
set_target_properties(kernels_cxx17_float PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_include_directories(kernels_cxx17_float PUBLIC ${_float_root})
target_compile_options(kernels_cxx17_float PRIVATE ${_strict} -fstack-usage)

bipedgen_add_test(controller_tests
  SOURCES controller_test.cc ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cc
  LIBS bipedgen::runtime bipedgen::model)

bipedgen_add_test(eigen_reference_tests
  SOURCES eigen_reference_test.cc ${PROJECT_SOURCE_DIR}/bench/eigen_reference.cc
  LIBS bipedgen::kernels kernels_cxx17_float Eigen3::Eigen)

# Under the sanitizers the double builds are left out, with the stack figures
# and the symbols: instrumentation changes neither the compiler's verdict on
# the code nor the plain build's figures, and adds stack and calls of its own.
if(NOT BIPEDGEN_SANITIZE)
  add_library(kernels_cxx17_double OBJECT ${_gen_cc})
  set_target_properties(kernels_cxx17_double PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(kernels_cxx17_double PRIVATE ${_strict} -fstack-usage)

  # The same with BIPEDGEN_KERNEL_LIBM (the C library's sin and cos), which must keep compiling:
  # at -O0 (after the build type's flags), as compiling is all it checks, in a third of -O3's time.
  add_library(kernels_cxx17_double_libm OBJECT ${_gen_cc})
  set_target_properties(kernels_cxx17_double_libm PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(kernels_cxx17_double_libm PRIVATE ${_strict} -O0)
  target_compile_definitions(kernels_cxx17_double_libm PRIVATE BIPEDGEN_KERNEL_LIBM)
  add_dependencies(eigen_reference_tests kernels_cxx17_double kernels_cxx17_double_libm)

  # ---- what the kernels' objects call: sin, cos, sqrt and nothing that allocates.
  add_test(NAME kernels_call_no_allocator
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBS=$<TARGET_FILE:bipedgen_kernels>|$<TARGET_FILE:kernels_cxx17_float>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_kernel_symbols.cmake)

  # ---- stack use of each kernel (gcc -fstack-usage of the C++17 builds above).
  add_test(NAME kernels_stack_usage
    COMMAND ${CMAKE_COMMAND} -DDIRS=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles -DLIMIT=65536
            -DMANIFESTS=${PROJECT_SOURCE_DIR}/generated -DFLOAT_MANIFESTS=${_float_dir}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/report_stack_usage.cmake)
endif()

# ---- install this build tree into a fresh prefix, then configure, build and
# run examples/controller against it (twice: whole package, kernels only).
add_test(NAME controller_example_against_installed_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_package -DBUILD_TYPE=$<CONFIG>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_run_example.cmake)
set_tests_properties(controller_example_against_installed_package PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
