# A user's controller on a derived robot package (robot_package_test.cc builds
# it): -DBIPEDGEN_PACKAGE_DIR=<folder> takes the package by add_subdirectory,
# else find_package(${BIPEDGEN_PACKAGE}) finds it installed (CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.16)
project(robot_package_consumer LANGUAGES CXX)
if(BIPEDGEN_PACKAGE_DIR)
  add_subdirectory(${BIPEDGEN_PACKAGE_DIR} package)
else()
  find_package(${BIPEDGEN_PACKAGE} CONFIG REQUIRED)
endif()
add_executable(eval_core eval_core.cc)
target_link_libraries(eval_core PRIVATE ${BIPEDGEN_TARGET})
set_target_properties(eval_core PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
