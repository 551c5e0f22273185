# cmake -DBUILD_DIR= -DSOURCE_DIR= -DWORK_DIR= [-DBUILD_TYPE=] -P installed_cli.cmake
# The command-line tools installed into a fresh prefix and run from elsewhere:
# no path into the source tree is built into them or the Python extension,
# the default robot and gait come from <prefix>/share/bipedgen, and with
# those gone the error names where they were looked for.
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
set(_prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${_prefix} --config ${BUILD_TYPE}
                RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${_rc}): ${_err}")
endif()

file(GLOB_RECURSE _binaries ${_prefix}/bin/* ${_prefix}/lib/*.so)
list(LENGTH _binaries _count)
if(_count LESS 2)
  message(FATAL_ERROR "expected bin/bipedgen, bin/bipedgen-derive (and the Python extension), found: ${_binaries}")
endif()
# Debug information records the sources' paths by design (Debug, RelWithDebInfo:
# the sanitizer build); the code itself must not, which a build without it shows.
if(BUILD_TYPE MATCHES "^(Release|MinSizeRel)$")
  foreach(_b IN LISTS _binaries)
    file(STRINGS ${_b} _hits REGEX "${SOURCE_DIR}")
    if(_hits)
      message(FATAL_ERROR "${_b} carries a source path: ${_hits}")
    endif()
  endforeach()
endif()

# ENV: the caller's BIPEDGEN_DATA_DIR must not steer the run.
set(_run ${CMAKE_COMMAND} -E env --unset=BIPEDGEN_DATA_DIR ${_prefix}/bin/bipedgen)
execute_process(COMMAND ${_run} analyze --out ${WORK_DIR}/out -q WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "installed bipedgen analyze failed (${_rc}): ${_out}")
endif()
file(READ ${WORK_DIR}/out/inputs.json _inputs)
string(FIND "${_inputs}" "${_prefix}/share/bipedgen/robots/trojnacki2011.urdf" _at)
if(_at EQUAL -1)
  message(FATAL_ERROR "the default robot was not the installed one:\n${_inputs}")
endif()

file(REMOVE_RECURSE ${_prefix}/share/bipedgen/robots)
execute_process(COMMAND ${_run} analyze --out ${WORK_DIR}/out2 -q WORKING_DIRECTORY ${WORK_DIR}
                RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
string(FIND "${_out}" "${_prefix}/share/bipedgen/robots/trojnacki2011.urdf" _at)
if(NOT _rc EQUAL 2 OR _at EQUAL -1 OR EXISTS ${WORK_DIR}/out2)
  message(FATAL_ERROR "without the data folder: expected exit 2 naming the missing robot and no output, got ${_rc}:\n${_out}")
endif()
message(STATUS "installed tools: no source path in ${_count} binaries; defaults from ${_prefix}/share/bipedgen")
