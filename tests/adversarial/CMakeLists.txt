# Adversarial gaits through the whole pipeline the app runs (plan, analyze,
# optimize) and through the bipedgen command.
bipedgen_add_test(adversarial_gaits_tests
  SOURCES adversarial_gaits_test.cc
  LIBS bipedgen::optimize bipedgen::runtime fmt::fmt)
target_compile_definitions(adversarial_gaits_tests PRIVATE BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>")
add_dependencies(adversarial_gaits_tests bipedgen)
