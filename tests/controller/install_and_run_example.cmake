# cmake -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= [-DBUILD_TYPE=] -P install_and_run_example.cmake
# What a controller's CI does: cmake --install the bipedgen build tree into a
# fresh prefix, configure examples/controller against the prefix alone (no
# path into the source or build tree), build it, run its tests. Then again
# asking for the kernels component only.
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
set(_prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    string(REPLACE ";" " " _cmd "${ARGN}")
    message(FATAL_ERROR "failed (${_rc}): ${_cmd}\n${_out}")
  endif()
  set(_last_output "${_out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${_prefix} --config ${BUILD_TYPE})

# The package must not point back into the tree it came from.
file(GLOB _cfg ${_prefix}/lib/cmake/bipedgen/*.cmake)
foreach(_f IN LISTS _cfg)
  file(READ ${_f} _text)
  foreach(_tree IN ITEMS ${SOURCE_DIR} ${BUILD_DIR})
    string(FIND "${_text}" "${_tree}" _at)
    if(NOT _at EQUAL -1)
      message(FATAL_ERROR "${_f} refers to ${_tree}")
    endif()
  endforeach()
endforeach()
foreach(_h IN ITEMS generated/biped_kernels.h generated/balance_left.h generated/kernel_math.h runtime/controller.h runtime/analysis.h
                    model/robot_model.h)
  if(NOT EXISTS ${_prefix}/include/bipedgen/${_h})
    message(FATAL_ERROR "not installed: include/bipedgen/${_h}")
  endif()
endforeach()

foreach(_variant IN ITEMS full kernels_only)
  set(_b ${WORK_DIR}/example_${_variant})
  set(_only OFF)
  if(_variant STREQUAL "kernels_only")
    set(_only ON)
  endif()
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/controller -B ${_b} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
      -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DBIPEDGEN_EXAMPLE_KERNELS_ONLY=${_only})
  run(${CMAKE_COMMAND} --build ${_b})
  run(${CMAKE_CTEST_COMMAND} --test-dir ${_b} --output-on-failure)
  message(STATUS "examples/controller (${_variant}) against ${_prefix}:\n${_last_output}")
endforeach()
if(EXISTS ${WORK_DIR}/example_full/balance_controller)
  run(${WORK_DIR}/example_full/balance_controller --seconds 1 --rate 1000)
  message(STATUS "${_last_output}")
endif()
