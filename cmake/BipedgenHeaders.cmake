# bipedgen_headers(<target> <folder>): the target's headers, <folder>/*.h, are
# included as <bipedgen/<folder>/...> through a folder of the build tree that
# holds only them (a link to the sources). A target sees the headers of the
# targets it links and no others, so an include against the data flow
# (docs/architecture.md) fails to build. Installed, the same paths sit under
# <prefix>/include.
set(BIPEDGEN_HEADER_STAGE "${PROJECT_BINARY_DIR}/include")
function(bipedgen_headers target folder)
  set(_stage "${BIPEDGEN_HEADER_STAGE}/${target}")
  set(_link "${_stage}/bipedgen/${folder}")
  get_filename_component(_parent "${_link}" DIRECTORY)
  file(MAKE_DIRECTORY "${_parent}")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${folder}" "${_link}" SYMBOLIC)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${_stage}>)
endfunction()
