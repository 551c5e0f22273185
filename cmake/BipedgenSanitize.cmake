# BIPEDGEN_SANITIZE (e.g. address,undefined): every target of the project,
# third-party code aside, compiled and linked with those sanitizers. The first
# finding ends the program (no recovery), so a test or fuzz run cannot pass
# over it; frame pointers keep the reports' stacks whole.
if(BIPEDGEN_SANITIZE)
  add_compile_options(-fsanitize=${BIPEDGEN_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${BIPEDGEN_SANITIZE})
  # GCC warns falsely about uninitialized values in sanitized code (its manual
  # advises against -Werror with sanitizers); in libstdc++'s <regex> at -O1, say.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
