# The data flow of docs/architecture.md enforced by the build: a source with
# the runtime's include path cannot include derive/'s headers, and can include
# those of what the runtime links (the control, so the first fails for the
# reason it should). Neither is built by default; the tests build them.
foreach(_case IN ITEMS runtime_includes_derive runtime_includes_kernels)
  add_library(layering_${_case} OBJECT EXCLUDE_FROM_ALL ${_case}.cc)
  target_link_libraries(layering_${_case} PRIVATE bipedgen::runtime)
  add_test(NAME layering_${_case}
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_${_case})
endforeach()
set_tests_properties(layering_runtime_includes_derive PROPERTIES
  PASS_REGULAR_EXPRESSION "bipedgen/derive/generate.h: No such file or directory")
# Two builds at once in one tree would race on its shared steps.
set_tests_properties(layering_runtime_includes_derive layering_runtime_includes_kernels PROPERTIES
  RESOURCE_LOCK build_tree)
