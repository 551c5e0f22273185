bipedgen_add_test(app_cli_tests SOURCES cli_test.cc LIBS)
target_compile_definitions(app_cli_tests PRIVATE BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>")
add_dependencies(app_cli_tests bipedgen)
