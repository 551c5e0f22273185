bipedgen_add_test(app_cli_tests SOURCES cli_test.cc derive_cli_test.cc LIBS)
target_compile_definitions(app_cli_tests PRIVATE BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>")
add_dependencies(app_cli_tests bipedgen)

# The mapping of errors to exit codes and messages, without the binary.
bipedgen_add_test(app_reporting_tests SOURCES reporting_test.cc LIBS bipedgen_app_common)

# The kernel loader: the G1's and the igus's packages compiled once into the
# build tree's kernel cache (every test's BIPEDGEN_KERNEL_CACHE, tests/CMakeLists.txt),
# the rebuild of a corrupted entry links by copying, compiling nothing.
bipedgen_add_test(app_robot_kernels_tests SOURCES robot_kernels_test.cc LIBS bipedgen_app_jobs bipedgen::derive)
target_compile_definitions(app_robot_kernels_tests PRIVATE BIPEDGEN_TEST_KERNEL_CACHE="${BIPEDGEN_TEST_KERNEL_CACHE}")

# bipedgen simulate end to end (MuJoCo).
bipedgen_add_test(app_simulate_tests SOURCES simulate_cli_test.cc LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(app_simulate_tests PRIVATE BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>")
add_dependencies(app_simulate_tests bipedgen)

# Every recording in data/gait through optimize and simulate (the main job).
bipedgen_add_test(app_gait_library_tests SOURCES gait_library_test.cc LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(app_gait_library_tests PRIVATE BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>")
add_dependencies(app_gait_library_tests bipedgen)

# The installed tools find their data without a built-in path.
add_test(NAME app_installed_cli_finds_its_data
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_cli -DBUILD_TYPE=$<CONFIG>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_cli.cmake)
set_tests_properties(app_installed_cli_finds_its_data PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The real robots in robots/ through analyze, optimize (both solvers) and
# simulate; their kernels compiled once into the build tree's kernel cache.
bipedgen_add_test(app_robot_cli_tests SOURCES robot_cli_test.cc LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(app_robot_cli_tests PRIVATE BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>")
add_dependencies(app_robot_cli_tests bipedgen)
