bipedgen_add_test(derive_tests
  SOURCES derive_test.cc general_derivation_test.cc concurrent_derivation_test.cc paper_test.cc
  LIBS bipedgen::derive Eigen3::Eigen)
# A general robot's package built with the system compiler and checked against
# MuJoCo's URDF import (about a minute: it compiles two robots' kernels).
bipedgen_add_test(robot_package_tests
  SOURCES robot_package_test.cc
  LIBS bipedgen::derive mujoco::mujoco fmt::fmt Eigen3::Eigen)
target_compile_definitions(robot_package_tests PRIVATE BIPEDGEN_CMAKE="${CMAKE_COMMAND}")
# The joint torques and the ZMP, point masses and rigid bodies, against MuJoCo's
# inverse dynamics of the same URDFs.
bipedgen_add_test(mujoco_dynamics_tests
  SOURCES mujoco_dynamics_test.cc
  LIBS bipedgen::derive mujoco::mujoco fmt::fmt Eigen3::Eigen urdfdom::urdfdom_model)
