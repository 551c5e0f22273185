# libFuzzer targets for the readers of outside input (docs/reliability.md): the
# OpenSim, CSV and BVH gait readers (the last with its role map) and the robot
# loader. Configured only with
# -DBIPEDGEN_FUZZ=ON (clang), which builds nothing else. BIPEDGEN_SANITIZE
# (address,undefined unless set) and coverage instrumentation apply to
# everything (top-level CMakeLists.txt); the fuzz targets link libFuzzer's main.

# The gait readers are a few files of runtime/ that need none of the rest of it
# (the kernels above all), so they are compiled here on their own.
add_library(bipedgen_fuzz_gait_io STATIC
  ${PROJECT_SOURCE_DIR}/runtime/gait_text.cc
  ${PROJECT_SOURCE_DIR}/runtime/gait_io.cc
  ${PROJECT_SOURCE_DIR}/runtime/bvh_skeleton.cc
  ${PROJECT_SOURCE_DIR}/runtime/bvh_reader.cc
  ${PROJECT_SOURCE_DIR}/runtime/bvh_map.cc
  ${PROJECT_SOURCE_DIR}/runtime/knee_convention.cc)
bipedgen_headers(bipedgen_fuzz_gait_io runtime)
target_link_libraries(bipedgen_fuzz_gait_io PUBLIC bipedgen::model PRIVATE fmt::fmt)
bipedgen_target(bipedgen_fuzz_gait_io)

# bipedgen_fuzzer(<name> <libs...>): <name>_fuzzer from <name>_fuzzer.cc; its
# seed corpus is fuzz/corpus/<name>/ and its dictionary fuzz/<name>.dict.
function(bipedgen_fuzzer name)
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_link_libraries(${name}_fuzzer PRIVATE ${ARGN})
  target_include_directories(${name}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR})  # fuzz/*_check.h
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  bipedgen_target(${name}_fuzzer)
endfunction()

bipedgen_fuzzer(gait_mot bipedgen_fuzz_gait_io)
bipedgen_fuzzer(gait_csv bipedgen_fuzz_gait_io)
bipedgen_fuzzer(gait_bvh bipedgen_fuzz_gait_io)
bipedgen_fuzzer(robot bipedgen::model)
