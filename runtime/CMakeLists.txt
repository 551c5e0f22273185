add_library(bipedgen_runtime
  gait_text.cc
  gait_io.cc
  knee_convention.cc
  bvh_skeleton.cc
  bvh_reader.cc
  bvh_map.cc
  motion.cc
  smoothing_spline.cc
  phases.cc
  sway.cc
  biped_model.cc
  analysis.cc
  analysis_output.cc
  joint_torques.cc
  torque_sensitivity.cc
  leg_ik.cc
  flat_floor.cc
  body_offset.cc
  sensitivity.cc
  controller.cc)
add_library(bipedgen::runtime ALIAS bipedgen_runtime)
bipedgen_headers(bipedgen_runtime runtime)
target_link_libraries(bipedgen_runtime
  PUBLIC bipedgen::model bipedgen::kernels Eigen3::Eigen
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
bipedgen_target(bipedgen_runtime)
