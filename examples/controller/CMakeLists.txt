# A downstream controller: builds against an installed bipedgen, never against
# its source tree.
#   cmake --install <bipedgen-build> --prefix <prefix>
#   cmake -S examples/controller -B <dir> -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build <dir> && <dir>/balance_controller
# -DBIPEDGEN_EXAMPLE_KERNELS_ONLY=ON asks for the kernels component only and
# builds the C++17, no-exceptions, no-RTTI program alone (no Eigen, fmt, ...).
cmake_minimum_required(VERSION 3.25)
project(bipedgen_controller_example LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(BIPEDGEN_EXAMPLE_KERNELS_ONLY "Use bipedgen::kernels only" OFF)

set(_warnings -Wall -Wextra -Wpedantic -Werror)

if(BIPEDGEN_EXAMPLE_KERNELS_ONLY)
  find_package(bipedgen 0.1 CONFIG REQUIRED COMPONENTS kernels)
else()
  find_package(bipedgen 0.1 CONFIG REQUIRED)
  # The fixed-rate loop on the controller API (runtime/controller.h).
  add_executable(balance_controller balance_controller.cc)
  target_link_libraries(balance_controller PRIVATE bipedgen::runtime)
  target_compile_options(balance_controller PRIVATE ${_warnings})
  target_compile_definitions(balance_controller PRIVATE
    BIPEDGEN_ROBOT="${bipedgen_DATA_DIR}/robots/trojnacki2011.urdf")
endif()

# The kernels alone, as in firmware: C++17, no exceptions, no RTTI.
add_executable(kernels_only kernels_only.cc)
target_link_libraries(kernels_only PRIVATE bipedgen::kernels)
set_target_properties(kernels_only PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(kernels_only PRIVATE ${_warnings} -fno-exceptions -fno-rtti)

enable_testing()
add_test(NAME kernels_only COMMAND kernels_only)
if(TARGET balance_controller)
  add_test(NAME balance_controller COMMAND balance_controller --seconds 2 --rate 1000)
endif()
