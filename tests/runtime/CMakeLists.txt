# gmock for its string matchers; fmt to write the CSV round-trip files.
bipedgen_add_test(runtime_gait_io_tests
  SOURCES gait_io_test.cc
  LIBS bipedgen::runtime GTest::gmock fmt::fmt)

bipedgen_add_test(runtime_analysis_tests
  SOURCES analysis_test.cc
  LIBS bipedgen::runtime)
