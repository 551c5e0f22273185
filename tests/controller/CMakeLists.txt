# The controller-facing side: the tick API against Analyze, the
# counting-allocator proof, the Eigen yardstick against BalanceLeft, the kernels
# built as firmware would (C++17, no exceptions, no RTTI; double and float)
# with their stack use, and the installed package used by examples/controller.

# ---- the kernels as C++17 without exceptions or RTTI, in double (as emitted)
# and in float (the emitted bodies with float for double and f-suffixed
# literals: the emitter has no scalar parameter yet, docs/controller.md).
set(_strict -Wall -Wextra -Wpedantic -Werror -fno-exceptions -fno-rtti)
file(GLOB _gen_cc CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*.cc)
file(GLOB _gen_h CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*.h)

add_library(kernels_cxx17_double OBJECT ${_gen_cc})
set_target_properties(kernels_cxx17_double PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(kernels_cxx17_double PRIVATE ${_strict} -fstack-usage)

# The same with BIPEDGEN_KERNEL_LIBM (the C library's sin and cos), which must keep compiling.
add_library(kernels_cxx17_double_libm OBJECT ${_gen_cc})
set_target_properties(kernels_cxx17_double_libm PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(kernels_cxx17_double_libm PRIVATE ${_strict})
target_compile_definitions(kernels_cxx17_double_libm PRIVATE BIPEDGEN_KERNEL_LIBM)

set(_float_root ${CMAKE_CURRENT_BINARY_DIR}/float_kernels)
set(_float_cc)
foreach(_f IN LISTS _gen_cc _gen_h)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_f})
  file(READ ${_f} _text)
  string(REPLACE "\"generated/" "\"float/" _text "${_text}")
  string(REPLACE "namespace kernels {" "namespace kernels_float {" _text "${_text}")
  string(REPLACE "namespace bipedgen::kernels {" "namespace bipedgen::kernels_float {" _text "${_text}")
  string(REGEX REPLACE "([0-9]+\\.[0-9]+)" "\\1f" _text "${_text}")
  string(REPLACE "double" "float" _text "${_text}")
  string(REPLACE "__builtin_##fn" "__builtin_##fn##f" _text "${_text}")  # sinf, cosf, ... under gcc
  get_filename_component(_name ${_f} NAME)
  set(_out ${_float_root}/float/${_name})
  set(_old "")
  if(EXISTS ${_out})
    file(READ ${_out} _old)
  endif()
  if(NOT _old STREQUAL _text)
    file(WRITE ${_out} "${_text}")
  endif()
  if(_name MATCHES "\\.cc$")
    list(APPEND _float_cc ${_out})
  endif()
endforeach()
add_library(kernels_cxx17_float STATIC ${_float_cc})
set_target_properties(kernels_cxx17_float PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_include_directories(kernels_cxx17_float PUBLIC ${_float_root})
target_compile_options(kernels_cxx17_float PRIVATE ${_strict} -fstack-usage)
# The kernels' own sin and cos are double; float uses the C library's sinf, cosf.
target_compile_definitions(kernels_cxx17_float PRIVATE BIPEDGEN_KERNEL_LIBM)

bipedgen_add_test(controller_tests
  SOURCES controller_test.cc ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cc
  LIBS bipedgen::runtime bipedgen::model)

bipedgen_add_test(eigen_reference_tests
  SOURCES eigen_reference_test.cc ${PROJECT_SOURCE_DIR}/bench/eigen_reference.cc
  LIBS bipedgen::kernels kernels_cxx17_float Eigen3::Eigen)
add_dependencies(eigen_reference_tests kernels_cxx17_double kernels_cxx17_double_libm)

# ---- what the kernels' objects call: sin, cos, sqrt and nothing that allocates.
add_test(NAME kernels_call_no_allocator
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBS=$<TARGET_FILE:bipedgen_kernels>|$<TARGET_FILE:kernels_cxx17_float>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_kernel_symbols.cmake)

# ---- stack use of each kernel (gcc -fstack-usage of the C++17 builds above).
add_test(NAME kernels_stack_usage
  COMMAND ${CMAKE_COMMAND} -DDIRS=${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles -DLIMIT=65536
          -DMANIFESTS=${PROJECT_SOURCE_DIR}/generated
          -P ${CMAKE_CURRENT_SOURCE_DIR}/report_stack_usage.cmake)

# ---- install this build tree into a fresh prefix, then configure, build and
# run examples/controller against it (twice: whole package, kernels only).
add_test(NAME controller_example_against_installed_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_package -DBUILD_TYPE=$<CONFIG>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_run_example.cmake)
set_tests_properties(controller_example_against_installed_package PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
