// The page's own template, style and scripts, embedded at build time from
// app/report/page.html, report.css, js/*.js and report.js
// (app/report/embed_assets.cmake).
#pragma once

#include <string_view>

namespace bipedgen::app::report::assets {

extern const std::string_view kPageHtml;
extern const std::string_view kReportCss;
// The scripts, in the order the page runs them (each uses the ones before).
extern const std::string_view kCommonJs;
extern const std::string_view kRobotJs;
extern const std::string_view kFiguresJs;
extern const std::string_view kViewsJs;
extern const std::string_view kView3dJs;
extern const std::string_view kReportJs;

}  // namespace bipedgen::app::report::assets
