# `cmake --install <build> --prefix <prefix>` puts bipedgen in a prefix for a
# controller to use (autodiff's packaging: exported namespaced targets, a
# generated package config and version file):
#
#   <prefix>/include/bipedgen/{generated,runtime,model}/*.h   as included in the build
#   <prefix>/lib/libbipedgen_{kernels,model,runtime}.a
#   <prefix>/lib/cmake/bipedgen/bipedgenConfig.cmake (+ Version, two target files)
#   <prefix>/share/bipedgen/generated/*.manifest.json           op counts, divisions
#   <prefix>/share/bipedgen/robots/, data/gait/                 the shipped robots and gaits
#   <prefix>/bin/bipedgen, bipedgen-derive                      the command-line tools
#
# Downstream: find_package(bipedgen CONFIG REQUIRED [COMPONENTS kernels runtime])
# and link bipedgen::kernels (the standard library only) or bipedgen::runtime
# (model, kernels, Eigen). A user includes <bipedgen/generated/biped_kernels.h>,
# <bipedgen/runtime/controller.h>: the targets carry -I<prefix>/include.
#
# Two export sets, so a kernels-only user needs none of the runtime's
# dependencies: bipedgenKernelsTargets.cmake and bipedgenRuntimeTargets.cmake.
# Included at the end of the top-level CMakeLists.txt, after every target exists.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(BIPEDGEN_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/bipedgen" CACHE STRING
    "Where bipedgenConfig.cmake goes, relative to the install prefix")

set_target_properties(bipedgen_kernels PROPERTIES EXPORT_NAME kernels)
set_target_properties(bipedgen_model PROPERTIES EXPORT_NAME model)
set_target_properties(bipedgen_runtime PROPERTIES EXPORT_NAME runtime)
# runtime/ and model/ headers use C++20 (<numbers>, <span>); the kernels need C++17 only.
target_compile_features(bipedgen_runtime INTERFACE cxx_std_20)
target_compile_features(bipedgen_model INTERFACE cxx_std_20)

install(TARGETS bipedgen_kernels EXPORT bipedgenKernelsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS bipedgen_model bipedgen_runtime EXPORT bipedgenRuntimeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

foreach(_dir IN ITEMS generated runtime model)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${_dir}/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/bipedgen/${_dir}"
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY "${PROJECT_SOURCE_DIR}/generated/" DESTINATION "${CMAKE_INSTALL_DATADIR}/bipedgen/generated"
        FILES_MATCHING PATTERN "*.manifest.json")
install(DIRECTORY "${BIPEDGEN_DATA_BUILD_DIR}/" DESTINATION "${CMAKE_INSTALL_DATADIR}/bipedgen")
# The command-line tools, which find their robot and gait in ../share/bipedgen (app/data_dir.h).
install(TARGETS bipedgen bipedgen-derive RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(EXPORT bipedgenKernelsTargets NAMESPACE bipedgen:: DESTINATION ${BIPEDGEN_INSTALL_CMAKEDIR})
install(EXPORT bipedgenRuntimeTargets NAMESPACE bipedgen:: DESTINATION ${BIPEDGEN_INSTALL_CMAKEDIR})

configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/bipedgenConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/bipedgenConfig.cmake"
  INSTALL_DESTINATION ${BIPEDGEN_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/bipedgenConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/bipedgenConfig.cmake" "${PROJECT_BINARY_DIR}/bipedgenConfigVersion.cmake"
        DESTINATION ${BIPEDGEN_INSTALL_CMAKEDIR})
