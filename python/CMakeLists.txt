# The Python module bipedgen (docs/python.md): the extension _bipedgen and the
# package around it, laid out in <build>/python/bipedgen so that
# PYTHONPATH=<build>/python imports it from the build tree.
pybind11_add_module(_bipedgen NO_EXTRAS
  src/module.cc
  src/errors.cc
  src/options.cc
  src/runs.cc
  src/kernels.cc
  src/derive.cc)
target_include_directories(_bipedgen PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(_bipedgen PRIVATE BIPEDGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(_bipedgen PRIVATE bipedgen_app_jobs bipedgen::derive fmt::fmt)
bipedgen_target(_bipedgen)
set(_package_dir "${PROJECT_BINARY_DIR}/python/bipedgen")
set_target_properties(_bipedgen PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_package_dir}")

# The pure-Python layer beside the extension, copied whenever it changes.
set(_sources bipedgen/__init__.py)
set(_copies)
foreach(_f IN LISTS _sources)
  add_custom_command(OUTPUT "${PROJECT_BINARY_DIR}/python/${_f}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/${_f}" "${PROJECT_BINARY_DIR}/python/${_f}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_f}")
  list(APPEND _copies "${PROJECT_BINARY_DIR}/python/${_f}")
endforeach()
add_custom_target(bipedgen_python_package ALL DEPENDS ${_copies})
add_dependencies(_bipedgen bipedgen_python_package)

# Where Debian's python3 looks under /usr and /usr/local alike (both
# <prefix>/lib/python3.X/dist-packages are on its path); another prefix needs PYTHONPATH.
set(BIPEDGEN_INSTALL_PYTHONDIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where the Python package goes, relative to the install prefix")
install(TARGETS _bipedgen LIBRARY DESTINATION "${BIPEDGEN_INSTALL_PYTHONDIR}/bipedgen")
install(FILES ${_sources} DESTINATION "${BIPEDGEN_INSTALL_PYTHONDIR}/bipedgen")

if(BIPEDGEN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
