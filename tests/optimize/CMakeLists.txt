# The sway optimization: derivatives against central differences, both
# backends on an analytic problem and on the default gait, infeasible cases,
# and the bipedgen optimize command end to end.
bipedgen_add_test(optimize_tests
  SOURCES
    sway_problem_test.cc
    backends_test.cc
    schur_kkt_solver_test.cc
    sway_optimizer_test.cc
    optimize_command_test.cc
    sagittal_balance_test.cc
    multi_start_test.cc
  LIBS bipedgen::optimize Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_definitions(optimize_tests PRIVATE BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>")
add_dependencies(optimize_tests bipedgen)
