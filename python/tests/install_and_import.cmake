# cmake -DBUILD_DIR= -DWORK_DIR= -DPYTHON= -DPYTHONDIR= -P install_and_import.cmake
# cmake --install into a fresh prefix, then Debian's python3 imports the
# package from there alone (run outside the build tree) and uses it.
set(_prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${_prefix}
                RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_VARIABLE _err)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${_rc}): ${_err}")
endif()
set(_site ${_prefix}/${PYTHONDIR})
if(NOT EXISTS ${_site}/bipedgen/__init__.py)
  message(FATAL_ERROR "not installed: ${_site}/bipedgen/__init__.py")
endif()
set(_check [=[
import os, sys
import numpy as np
import bipedgen
site = os.path.realpath(sys.argv[1])
assert os.path.realpath(bipedgen.__file__).startswith(site), bipedgen.__file__
assert os.path.realpath(bipedgen._core.__file__).startswith(site), bipedgen._core.__file__
out = bipedgen.kernels.balance_left(np.zeros((3, 12)), np.zeros((3, 12)), np.zeros((3, 12)))
assert out.shape == (3, 47)
r = bipedgen.analyze(quiet=True, amplitude=0.1)
assert r.analysis_json["samples"]["count"] == len(r.plan.t)
print("imported from", os.path.dirname(bipedgen.__file__))
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH PYTHONPATH=${_site} PYTHONDONTWRITEBYTECODE=1
                        ${PYTHON} -c "${_check}" ${_site}
                WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "the installed package does not work (${_rc}):\n${_out}")
endif()
message(STATUS "${_out}")
