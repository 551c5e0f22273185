// The page's own template, style and script, embedded at build time from
// app/report/page.html, report.css and report.js (app/report/embed_assets.cmake).
#pragma once

#include <string_view>

namespace bipedgen::app::report::assets {

extern const std::string_view kPageHtml;
extern const std::string_view kReportCss;
extern const std::string_view kReportJs;

}  // namespace bipedgen::app::report::assets
