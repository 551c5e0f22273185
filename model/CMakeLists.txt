# The shipped robot's files as text in the library (shipped_robot.h); CMake
# configures again when they change.
set(shipped_urdf "${PROJECT_SOURCE_DIR}/robots/trojnacki2011.urdf")
set(shipped_roles "${PROJECT_SOURCE_DIR}/robots/trojnacki2011.roles.json")
file(READ "${shipped_urdf}" BIPEDGEN_SHIPPED_URDF)
file(READ "${shipped_roles}" BIPEDGEN_SHIPPED_ROLES)
configure_file(shipped_robot_text.cc.in "${CMAKE_CURRENT_BINARY_DIR}/shipped_robot_text.cc" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${shipped_urdf}" "${shipped_roles}")

add_library(bipedgen_model
  input_error.cc
  input_file.cc
  input_text.cc
  robot_model.cc
  robot_kinematics.cc
  robot_loader.cc
  loader_support.cc
  urdf_checks.cc
  role_map.cc
  leg_chain.cc
  foot_sole.cc
  link_masses.cc
  paper_parameters.cc
  rigid_inertia.cc
  shipped_robot.cc
  "${CMAKE_CURRENT_BINARY_DIR}/shipped_robot_text.cc")
add_library(bipedgen::model ALIAS bipedgen_model)
bipedgen_headers(bipedgen_model model)
target_link_libraries(bipedgen_model
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model nlohmann_json::nlohmann_json fmt::fmt)
bipedgen_target(bipedgen_model)
