# Every dependency comes from Debian's packages (scripts/bootstrap installs them),
# found through its own CMake config or its pkg-config file. Nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(fmt REQUIRED CONFIG)
# The fuzz build has the model and the gait reader only: the above is all they use.
if(BIPEDGEN_FUZZ)
  return()
endif()
find_package(CLI11 REQUIRED CONFIG)
find_package(NLopt REQUIRED CONFIG)
# MuJoCo 2.2 (libmujoco-dev); its config names /usr/include/libqhull_r (libqhull-dev).
find_package(mujoco 2.2 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
if(BIPEDGEN_PYTHON)
  # Debian's python3 (python3-dev, python3-numpy, pybind11-dev), not one found
  # first on PATH: the module is installed where /usr/bin/python3 looks.
  set(Python3_FIND_UNVERSIONED_NAMES FIRST)
  if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 REQUIRED CONFIG)
endif()
if(BIPEDGEN_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
endif()
if(BIPEDGEN_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()

