bipedgen_add_test(model_tests
  SOURCES robot_loader_test.cc robot_loader_errors_test.cc real_robots_test.cc rigid_inertia_test.cc
  # urdfdom directly: the kinematics cross-check walks urdfdom's own tree.
  LIBS bipedgen::model urdfdom::urdfdom_model GTest::gmock)
# MuJoCo's URDF import: an engine of its own reading the same files.
bipedgen_add_test(model_engine_tests
  SOURCES independent_engine_test.cc
  LIBS bipedgen::model mujoco::mujoco)
