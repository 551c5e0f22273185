// The report as one self-contained HTML page: the page template, its style
// and scripts (app/report/page.html, report.css, js/*.js, report.js, embedded in the
// binary at build time), the plotting libraries read from their Debian
// packages and inlined, and the run's data as a JSON block. Nothing on the
// page is fetched from the network.
#pragma once

#include <string>

#include <bipedgen/app/report/report_data.h>

namespace bipedgen::app::report {

// The JavaScript libraries the page inlines, as read from the system.
struct Libraries {
  std::string chart_js;       // Chart.js 3.x (libjs-chart.js)
  std::string chart_js_path;
  std::string three_js;       // three.js (libjs-three); empty without the 3D view
  std::string three_js_path;
  std::string orbit_controls_js;  // three.js' OrbitControls, if the package has it (optional)
};

// The Debian packages' folder, /usr/share/javascript unless BIPEDGEN_JS_DIR is set.
std::string DefaultJavaScriptDir();

// Reads chart.js/chart.min.js (or chart.js) and, with with_3d, three/three.min.js
// (and three/examples/js/controls/OrbitControls.js) under dir. Throws
// InputError naming the Debian package when a required file is missing.
Libraries LoadLibraries(const std::string& dir, bool with_3d);

// The complete page.
std::string RenderPage(const ReportInputs& in, const Libraries& libs);

// Text placed inside <script>: "</script" and "<!--" cannot end or confuse the
// element (written "<\/script", "<\!--", which JavaScript reads the same).
std::string EscapeScript(std::string_view js);
// JSON placed inside <script type="application/json">: every '<' as \u003c.
std::string EscapeJsonForScript(std::string_view json);

// The joint trajectories for replay beside the URDF: t_s, the 12 joint angles
// [rad] under their URDF joint names (q order), then base_x_m, base_y_m,
// base_z_m: the position of the URDF's root link (R) in O (it does not rotate).
std::string RobotTrajectoryCsv(const ColumnTable& run, const RobotInfo& robot);

}  // namespace bipedgen::app::report
