# Project code builds warning-free; third-party headers come in as SYSTEM.
add_library(bipedgen_warnings INTERFACE)
target_compile_options(bipedgen_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

# bipedgen_target(<name>): apply the project's warning policy to a target.
# BUILD_INTERFACE: a static library's private links show in its exported
# interface as LINK_ONLY; the flags are the build's, not the package's.
function(bipedgen_target name)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:bipedgen_warnings>)
endfunction()
