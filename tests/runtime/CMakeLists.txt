# gmock for its string matchers; fmt to write the CSV round-trip files.
bipedgen_add_test(runtime_gait_io_tests
  SOURCES gait_io_test.cc
  LIBS bipedgen::runtime GTest::gmock fmt::fmt)

# The BVH reader and its role map: known angles, every error, the CMU walks.
bipedgen_add_test(runtime_bvh_reader_tests
  SOURCES bvh_reader_test.cc bvh_errors_test.cc
  LIBS bipedgen::runtime GTest::gmock fmt::fmt)

bipedgen_add_test(runtime_analysis_tests
  SOURCES analysis_test.cc ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cc
  LIBS bipedgen::runtime)

# Seeded random walks, corrupted inputs, phases, sway, margins and controller
# states: the runtime's properties for any input.
bipedgen_add_test(runtime_property_tests
  SOURCES property_test.cc
  LIBS bipedgen::runtime fmt::fmt)

# The leg IK and the LegKinematics kernel's Jacobian.
bipedgen_add_test(runtime_leg_ik_tests
  SOURCES leg_ik_test.cc
  LIBS bipedgen::runtime)

# The walk on a flat floor.
bipedgen_add_test(runtime_flat_floor_tests
  SOURCES flat_floor_test.cc
  LIBS bipedgen::runtime)
