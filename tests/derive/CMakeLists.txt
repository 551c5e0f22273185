bipedgen_add_test(derive_tests
  SOURCES derive_test.cc
  LIBS bipedgen::derive Eigen3::Eigen)
