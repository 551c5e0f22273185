# The sway optimization: the problem stated once (nlp.h, sway_problem.h) and
# one thin adapter per solver. The solvers' headers stay private.
find_package(LAPACK REQUIRED)  # the Schur complement's dsytrf (schur_kkt_solver.cc)
add_library(bipedgen_optimize
  nlp.cc
  solve_status.cc
  sway_problem.cc
  ipopt_backend.cc
  schur_kkt_solver.cc
  nlopt_backend.cc
  working_set.cc
  sway_optimizer.cc
  sway_output.cc)
add_library(bipedgen::optimize ALIAS bipedgen_optimize)
bipedgen_headers(bipedgen_optimize optimize)
target_link_libraries(bipedgen_optimize
  PUBLIC bipedgen::runtime
  PRIVATE PkgConfig::IPOPT NLopt::nlopt LAPACK::LAPACK fmt::fmt nlohmann_json::nlohmann_json)
bipedgen_target(bipedgen_optimize)
