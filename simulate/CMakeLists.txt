# The planned walk in MuJoCo (Debian libmujoco-dev): downstream of runtime, beside optimize.
add_library(bipedgen_simulate
  mjcf.cc
  engine.cc
  simulation.cc
  foot_admittance.cc
  verdict.cc
  sim_output.cc)
add_library(bipedgen::simulate ALIAS bipedgen_simulate)
bipedgen_headers(bipedgen_simulate simulate)
target_link_libraries(bipedgen_simulate
  PUBLIC bipedgen::runtime bipedgen::model mujoco::mujoco
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
bipedgen_target(bipedgen_simulate)
