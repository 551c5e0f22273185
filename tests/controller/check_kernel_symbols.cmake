# cmake -DNM=<nm> -DLIBS=<a|b> -P check_kernel_symbols.cmake
# The kernels' objects may call the math library and nothing else: no
# operator new, malloc, exception machinery or I/O. The batch kernels'
# target_clones add libgcc's CPU detection (__cpu_model, read once by the
# ifunc resolver through the GOT, _GLOBAL_OFFSET_TABLE_; __cpu_indicator_init
# fills it at load time).
string(REPLACE "|" ";" LIBS "${LIBS}")
foreach(_lib IN LISTS LIBS)
  execute_process(COMMAND ${NM} -u -C ${_lib} OUTPUT_VARIABLE _out RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${NM} -u ${_lib} failed")
  endif()
  string(REGEX MATCHALL "U [^\n]+" _undef "${_out}")
  list(TRANSFORM _undef REPLACE "^U " "")
  list(REMOVE_DUPLICATES _undef)
  message(STATUS "${_lib}: calls ${_undef}")
  foreach(_s IN LISTS _undef)
    if(NOT _s MATCHES "^(sin|cos|sqrt|sinf|cosf|sqrtf|sincos|sincosf|__cpu_model|__cpu_indicator_init|_GLOBAL_OFFSET_TABLE_)$")
      message(FATAL_ERROR "${_lib} references ${_s}: kernels may call the math library only")
    endif()
  endforeach()
endforeach()
