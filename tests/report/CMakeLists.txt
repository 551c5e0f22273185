# bipedgen report: the page's content (report_page_test.cc), its physics
# section from bipedgen simulate's files (report_physics_test.cc) and the page
# in headless Chromium (browser_test.cc). All run the bipedgen executable.
add_executable(report_tests report_page_test.cc report_physics_test.cc browser_test.cc)
target_link_libraries(report_tests PRIVATE bipedgen_report nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(report_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(report_tests PRIVATE
  BIPEDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIPEDGEN_EXE="$<TARGET_FILE:bipedgen>"
  BIPEDGEN_REPORT_ARTIFACT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  BIPEDGEN_REPORT_SELFTEST_JS="${CMAKE_CURRENT_SOURCE_DIR}/report_selftest.js")
add_dependencies(report_tests bipedgen)
bipedgen_target(report_tests)

gtest_discover_tests(report_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "report_tests."
  TEST_FILTER "-ReportBrowser.*"
  PROPERTIES ENVIRONMENT "BIPEDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The browser test: Chromium is installed by its fixture only (and only when
# this test runs); the test reports SKIPPED, not passed, without a browser.
add_test(NAME report_tests.setup_chromium COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/setup_chromium.sh)
set_tests_properties(report_tests.setup_chromium PROPERTIES FIXTURES_SETUP report_chromium TIMEOUT 1200)
add_test(NAME report_tests.ReportBrowser.PageRendersPlaysAndPlotsTheCsvNumbers
  COMMAND report_tests --gtest_filter=ReportBrowser.PageRendersPlaysAndPlotsTheCsvNumbers)
set_tests_properties(report_tests.ReportBrowser.PageRendersPlaysAndPlotsTheCsvNumbers PROPERTIES
  FIXTURES_REQUIRED report_chromium
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
  TIMEOUT 600
  ENVIRONMENT "BIPEDGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
