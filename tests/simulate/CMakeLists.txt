# The MuJoCo replay against the kernels and against physical expectations.
bipedgen_add_test(simulate_tests
  SOURCES simulation_test.cc model_test.cc
  LIBS bipedgen::simulate bipedgen::runtime)
