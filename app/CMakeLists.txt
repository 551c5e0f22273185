add_executable(bipedgen
  main.cc
  analyze_command.cc
  derive_command.cc
  input_summary.cc
  output_files.cc
  pipeline.cc)
target_include_directories(bipedgen PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bipedgen PRIVATE
  BIPEDGEN_VERSION="${PROJECT_VERSION}"
  BIPEDGEN_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bipedgen PRIVATE
  bipedgen::model bipedgen::derive bipedgen::runtime CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
bipedgen_target(bipedgen)
