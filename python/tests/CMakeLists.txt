# The Python module's tests (pytest), against the bipedgen command for the
# default run. One ctest entry: the session fixtures run the main job once.
add_test(NAME python_tests
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}")
set_tests_properties(python_tests PROPERTIES
  TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;BIPEDGEN_EXE=$<TARGET_FILE:bipedgen>;BIPEDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")

# The installed package, imported by Debian's python3 from the prefix alone.
add_test(NAME python_installed_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed_package
          -DPYTHON=${Python3_EXECUTABLE} -DPYTHONDIR=${BIPEDGEN_INSTALL_PYTHONDIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_import.cmake)
set_tests_properties(python_installed_package PROPERTIES TIMEOUT 300)
