bipedgen_add_test(motion_tests
  SOURCES smoothing_spline_test.cc motion_test.cc
  LIBS bipedgen::runtime)
