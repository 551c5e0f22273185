add_subdirectory(symbolic)

# The paper's derivations over the robot's chain, and the derive tool.
add_library(bipedgen_derive
  biped/parameters.cc
  biped/double_support.cc
  biped/derivation.cc
  biped/kernels.cc
  biped/paper.cc
  biped/paper_document.cc
  generate.cc
  package.cc)
add_library(bipedgen::derive ALIAS bipedgen_derive)
bipedgen_headers(bipedgen_derive derive)
target_link_libraries(bipedgen_derive PUBLIC bipedgen::symbolic bipedgen::model PRIVATE fmt::fmt)
bipedgen_target(bipedgen_derive)
