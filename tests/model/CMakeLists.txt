bipedgen_add_test(model_tests
  SOURCES robot_loader_test.cc robot_loader_errors_test.cc
  # urdfdom directly: the kinematics cross-check walks urdfdom's own tree.
  LIBS bipedgen::model urdfdom::urdfdom_model GTest::gmock)
