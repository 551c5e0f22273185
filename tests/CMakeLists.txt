include(GoogleTest)

# The kernel cache (app/robot_kernels.h) every test of the build tree shares:
# each robot's kernels are compiled once per build, and never into $HOME. An
# entry is named by the digest of what is compiled (the compiler too), so two
# build trees may share one (scripts/test-sanitize uses the ordinary build's).
# The tests compile those kernels at -O0 (BIPEDGEN_KERNEL_CXXFLAGS, after the
# product's -O2): they check that the kernels compile, load and agree, which
# holds at any level (IEEE arithmetic, no contraction), in half the time.
set(BIPEDGEN_TEST_KERNEL_CACHE "${PROJECT_BINARY_DIR}/kernel_cache" CACHE PATH
  "The kernel cache the tests share (BIPEDGEN_KERNEL_CACHE of every test)")

# bipedgen_add_test(<name> SOURCES <files...> LIBS <targets...>): one GoogleTest
# binary, its tests registered with ctest one by one. Tests find the shipped
# robot and gait through BIPEDGEN_SOURCE_DIR, and include tests/support/ from
# the project's root.
function(bipedgen_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BIPEDGEN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  bipedgen_target(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}."
    PROPERTIES ENVIRONMENT
      "BIPEDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};BIPEDGEN_KERNEL_CACHE=${BIPEDGEN_TEST_KERNEL_CACHE};BIPEDGEN_KERNEL_CXXFLAGS=-O0")
endfunction()

add_subdirectory(model)
add_subdirectory(runtime)
add_subdirectory(motion)
add_subdirectory(symbolic)
add_subdirectory(derive)
add_subdirectory(kernels)
add_subdirectory(app)
add_subdirectory(optimize)
add_subdirectory(controller)
add_subdirectory(report)
add_subdirectory(simulate)
add_subdirectory(layering)
add_subdirectory(adversarial)
add_subdirectory(docs)
