# docs/errors.md against the sources and the test binaries it names.
set(_catalogue_binaries
  model_tests runtime_gait_io_tests runtime_bvh_reader_tests runtime_analysis_tests runtime_property_tests motion_tests optimize_tests
  app_cli_tests app_reporting_tests report_tests adversarial_gaits_tests controller_tests
  simulate_tests app_simulate_tests runtime_flat_floor_tests derive_tests app_robot_kernels_tests)
set(_catalogue_map "")
foreach(_b IN LISTS _catalogue_binaries)
  list(APPEND _catalogue_map "${_b}=$<TARGET_FILE:${_b}>")
endforeach()
list(JOIN _catalogue_map "," _catalogue_map)
bipedgen_add_test(error_catalogue_tests SOURCES error_catalogue_test.cc LIBS)
target_compile_definitions(error_catalogue_tests PRIVATE BIPEDGEN_TEST_BINARIES="${_catalogue_map}")
add_dependencies(error_catalogue_tests ${_catalogue_binaries})

# Nothing in the product, its tests or its docs refers to a file outside the
# repository or to an issue number (bench/ excepted).
bipedgen_add_test(standalone_tests SOURCES standalone_test.cc LIBS)
