# bipedgen::symbolic: the expression engine (docs/symbolic.md). Standard
# library and fmt only.
add_library(bipedgen_symbolic
  graph.cc
  expr.cc
  number.cc
  print.cc
  differentiate.cc
  substitute.cc
  evaluate.cc
  kernel.cc
  kernel_schedule.cc
  kernel_printer.cc
  kernel_math_prologue.cc
  kernel_batch.cc
  prefault.cc
  interpret.cc
  zero_test.cc
  solve.cc
  traversal.cc)
add_library(bipedgen::symbolic ALIAS bipedgen_symbolic)
bipedgen_headers(bipedgen_symbolic derive/symbolic)
target_link_libraries(bipedgen_symbolic PRIVATE fmt::fmt)
bipedgen_target(bipedgen_symbolic)
