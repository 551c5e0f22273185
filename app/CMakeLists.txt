# What both executables share: options, errors, atomic output, the derive command.
add_library(bipedgen_app_common STATIC
  cli.cc
  cli_commands.cc
  data_dir.cc
  derive_command.cc
  output_files.cc)
bipedgen_headers(bipedgen_app_common app)
target_link_libraries(bipedgen_app_common PUBLIC
  bipedgen::model bipedgen::derive CLI11::CLI11 fmt::fmt ${CMAKE_DL_LIBS})
bipedgen_target(bipedgen_app_common)

# The data folder of the build tree (BIPEDGEN_DATA_BUILD_DIR), copied afresh
# whenever a shipped file changes; installed as <prefix>/share/bipedgen.
file(GLOB_RECURSE _shipped CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/robots/*" "${PROJECT_SOURCE_DIR}/data/gait/*")
add_custom_command(OUTPUT "${BIPEDGEN_DATA_BUILD_DIR}/.copied"
  COMMAND ${CMAKE_COMMAND} -E rm -rf "${BIPEDGEN_DATA_BUILD_DIR}"
  COMMAND ${CMAKE_COMMAND} -E copy_directory "${PROJECT_SOURCE_DIR}/robots" "${BIPEDGEN_DATA_BUILD_DIR}/robots"
  COMMAND ${CMAKE_COMMAND} -E copy_directory "${PROJECT_SOURCE_DIR}/data/gait" "${BIPEDGEN_DATA_BUILD_DIR}/data/gait"
  COMMAND ${CMAKE_COMMAND} -E touch "${BIPEDGEN_DATA_BUILD_DIR}/.copied"
  DEPENDS ${_shipped}
  COMMENT "Copying the shipped robots and gaits to ${BIPEDGEN_DATA_BUILD_DIR}")
add_custom_target(bipedgen_data ALL DEPENDS "${BIPEDGEN_DATA_BUILD_DIR}/.copied")
add_dependencies(bipedgen_app_common bipedgen_data)

# bipedgen-derive needs no runtime: it regenerates generated/ whatever state it is in.
add_executable(bipedgen-derive derive_main.cc)
target_link_libraries(bipedgen-derive PRIVATE bipedgen_app_common)
bipedgen_target(bipedgen-derive)

# The report's page assembly (app/report/), and the report subcommand below.
add_subdirectory(report)

# The commands' work without their files and terminal output: the bipedgen
# command and the Python module (python/) both call it.
add_library(bipedgen_app_jobs STATIC
  pipeline.cc
  input_summary.cc
  run_folder.cc
  optimize_job.cc
  simulate_job.cc
  robot_kernels.cc
  kernel_cache.cc
  kernel_compiler.cc
  kernel_library.cc)
target_link_libraries(bipedgen_app_jobs PUBLIC
  bipedgen_app_common bipedgen::runtime bipedgen::optimize bipedgen::simulate nlohmann_json::nlohmann_json
  ${CMAKE_DL_LIBS})
# Another robot's kernels are compiled at run time (robot_kernels.h) with the
# compiler bipedgen was built with, unless CXX names another.
target_compile_definitions(bipedgen_app_jobs PRIVATE BIPEDGEN_CXX_COMPILER="${CMAKE_CXX_COMPILER}")
bipedgen_target(bipedgen_app_jobs)

add_executable(bipedgen
  main.cc
  analyze_command.cc
  optimize_command.cc
  report_command.cc
  simulate_command.cc)
target_compile_definitions(bipedgen PRIVATE BIPEDGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(bipedgen PRIVATE bipedgen_app_jobs)
target_link_libraries(bipedgen PRIVATE bipedgen_report)
bipedgen_target(bipedgen)
