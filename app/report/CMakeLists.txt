# bipedgen report's page: the figures as data, the page template with its
# style and script (embedded into the binary at build time), the plotting
# libraries inlined from their Debian packages when the page is written.
set(_assets
  ${CMAKE_CURRENT_SOURCE_DIR}/page.html
  ${CMAKE_CURRENT_SOURCE_DIR}/report.css
  ${CMAKE_CURRENT_SOURCE_DIR}/js/common.js
  ${CMAKE_CURRENT_SOURCE_DIR}/js/robot.js
  ${CMAKE_CURRENT_SOURCE_DIR}/js/figures.js
  ${CMAKE_CURRENT_SOURCE_DIR}/js/views.js
  ${CMAKE_CURRENT_SOURCE_DIR}/js/view3d.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report.js)
set(_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc)
add_custom_command(
  OUTPUT ${_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_assets_cc}
          "-DINPUTS=kPageHtml=${CMAKE_CURRENT_SOURCE_DIR}/page.html|kReportCss=${CMAKE_CURRENT_SOURCE_DIR}/report.css|kCommonJs=${CMAKE_CURRENT_SOURCE_DIR}/js/common.js|kRobotJs=${CMAKE_CURRENT_SOURCE_DIR}/js/robot.js|kFiguresJs=${CMAKE_CURRENT_SOURCE_DIR}/js/figures.js|kViewsJs=${CMAKE_CURRENT_SOURCE_DIR}/js/views.js|kView3dJs=${CMAKE_CURRENT_SOURCE_DIR}/js/view3d.js|kReportJs=${CMAKE_CURRENT_SOURCE_DIR}/report.js"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${_assets} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the report page's template, style and script"
  VERBATIM)

add_library(bipedgen_report STATIC
  column_table.cc
  report_data.cc
  report_page.cc
  simulation_data.cc
  ${_assets_cc})
bipedgen_headers(bipedgen_report app/report)
target_link_libraries(bipedgen_report
  PUBLIC bipedgen::model nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
bipedgen_target(bipedgen_report)
