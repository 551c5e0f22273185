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
  paper_parameters.cc)
add_library(bipedgen::model ALIAS bipedgen_model)
bipedgen_headers(bipedgen_model model)
target_link_libraries(bipedgen_model
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model nlohmann_json::nlohmann_json fmt::fmt)
bipedgen_target(bipedgen_model)
