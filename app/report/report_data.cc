#include <bipedgen/app/report/report_data.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <set>

namespace bipedgen::app::report {
namespace {

using nlohmann::ordered_json;

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kMm = 1000.0;
constexpr const char* kLeg[2] = {"L", "R"};
// Leg colours used throughout the page: left blue, right red (as in the animation).
constexpr const char* kLegColor[2] = {"#1f5fbf", "#d0312d"};
// One colour per joint number (th1..th6); the right leg dashed.
constexpr const char* kJointColor[6] = {"#7f7f7f", "#9467bd", "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e"};
constexpr const char* kAxis[3] = {"x", "y", "z"};

std::string Joint(int leg, int k, const char* unit) { return fmt::format("th{}{}_{}", kLeg[leg], k, unit); }
std::string Point(const std::string& prefix, int axis, const char* unit = "m") {
  return fmt::format("{}_{}_{}", prefix, kAxis[axis], unit);
}

// One plotted line: point i = (sx * x[i], oy + sy * y[i]) of the table's columns.
struct Series {
  std::string label{};
  std::string y{};
  double sy = 1.0;
  std::string color{};
  bool dash = false;
  std::string table = "run";
  std::string x = "t_s";
  double sx = 1.0;
  double oy = 0.0;
  bool stepped = false;
  std::string axis = "y";
  double width = 1.5;
  std::string mask{};  // a column of the table: rows where it is 0 are not plotted ("" all rows)
};

ordered_json ToJson(const Series& s) {
  ordered_json j = {{"label", s.label}, {"table", s.table}, {"x", s.x}, {"y", s.y},
                    {"sx", s.sx},       {"sy", s.sy},       {"oy", s.oy}, {"axis", s.axis},
                    {"color", s.color}, {"dash", s.dash},   {"stepped", s.stepped}, {"width", s.width}};
  if (!s.mask.empty()) j["mask"] = s.mask;  // only where used: the specs without one stay as they were
  return j;
}

struct Figure {
  std::string id{}, group{}, title{}, kind = "time";
  std::string x_label = "t [s]", y_label{}, y2_label{};
  std::vector<Series> series{};
  ordered_json inline_sets = ordered_json::array();  // datasets that carry their points
  std::vector<Series> markers{};                     // the cursor: points at the animation's time
  bool equal_aspect = false;
  std::string shade = "run";  // the table whose double-support windows are shaded ("" none)
  std::string caption{};
  std::optional<double> fall_s{};  // time plots: the simulated walk fell here (marked, later times shaded)
  std::optional<double> x_max{};   // time plots: the axis ends here rather than at the run's end
};

ordered_json ToJson(const Figure& f) {
  ordered_json sets = ordered_json::array();
  for (const Series& s : f.series) sets.push_back(ToJson(s));
  for (const ordered_json& s : f.inline_sets) sets.push_back(s);
  ordered_json markers = ordered_json::array();
  for (const Series& m : f.markers) markers.push_back(ToJson(m));
  ordered_json j = {{"id", f.id},           {"group", f.group},     {"title", f.title},
                    {"kind", f.kind},       {"x_label", f.x_label}, {"y_label", f.y_label},
                    {"y2_label", f.y2_label}, {"datasets", sets},   {"markers", markers},
                    {"equal_aspect", f.equal_aspect}, {"shade", f.shade}, {"caption", f.caption}};
  if (f.fall_s) j["fall_s"] = *f.fall_s;
  if (f.x_max) j["x_max"] = *f.x_max;
  return j;
}

// Both legs' series of one column pattern.
std::vector<Series> Legs(const std::string& what, const std::function<std::string(int)>& column, double scale,
                         const std::string& table = "run") {
  std::vector<Series> s;
  for (int j = 0; j < 2; ++j) {
    Series x;
    x.label = fmt::format("{} {}", what, kLeg[j]);
    x.y = column(j);
    x.sy = scale;
    x.color = kLegColor[j];
    x.table = table;
    s.push_back(x);
  }
  return s;
}

// A value from the summary for a table cell: numbers with their significant
// digits, missing keys as a dash (the summary may come from another version).
std::string Cell(const ordered_json& j, std::initializer_list<const char*> path, double scale = 1.0,
                 const char* unit = "") {
  const ordered_json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return "—";
    p = &(*p)[k];
  }
  if (p->is_number()) return fmt::format("{:.4g}{}", p->get<double>() * scale, unit);
  if (p->is_boolean()) return p->get<bool>() ? "yes" : "no";
  if (p->is_string()) return p->get<std::string>();
  if (p->is_array()) {
    std::string s;
    for (std::size_t i = 0; i < p->size() && i < 8; ++i) {
      const ordered_json& e = (*p)[i];
      s += (i ? ", " : "") + (e.is_number() ? fmt::format("{:.4g}", e.get<double>() * scale) : e.dump());
    }
    if (p->size() > 8) s += fmt::format(", … ({} in all)", p->size());
    return s + unit;
  }
  return p->dump();
}

std::string MarginCell(const ordered_json& s, const char* kind) {
  const std::string v = Cell(s, {"zmp_margin", kind, "min_m"}, kMm, " mm");
  if (v == "—") return v;
  return v + " at t = " + Cell(s, {"zmp_margin", kind, "t_s"}, 1.0, " s") + " (support " +
         Cell(s, {"zmp_margin", kind, "support"}) + ")";
}

ordered_json SummaryRows(const ReportInputs& in) {
  const ordered_json& s = in.summary;
  ordered_json rows = ordered_json::array();
  const auto row = [&](const std::string& k, const std::string& v) { rows.push_back({k, v}); };
  row("robot", in.robot.name + " (" + in.robot.urdf_path + ")");
  row("foot sole (L, R)", fmt::format("{:.0f} × {:.0f} mm, {:.0f} × {:.0f} mm", in.robot.foot[0].length * kMm,
                                      in.robot.foot[0].width * kMm, in.robot.foot[1].length * kMm,
                                      in.robot.foot[1].width * kMm));
  row("sway amplitude th2", Cell(s, {"sway", "amplitude_rad"}, 1.0, " rad"));
  row("sway phase delta", Cell(s, {"sway", "phase_rad"}, 1.0, " rad"));
  row("ZMP form for margins", Cell(s, {"sway", "zmp_form"}));
  row("time scale", Cell(s, {"time_scale", "mode"}) + ", slow-down x" + Cell(s, {"time_scale", "factor"}) + ", " +
                        Cell(s, {"time_scale", "seconds_per_recorded_sample"}, 1.0, " s") + " per recorded sample");
  row("robot duration", Cell(s, {"time_scale", "robot_duration_s"}, 1.0, " s"));
  row("samples", fmt::format("{}", in.run.rows()));
  row("steps (support changes)", Cell(s, {"phases", "support_changes"}));
  row("step lengths", Cell(s, {"phases", "step_lengths_m"}, kMm, " mm"));
  row("foot clearance", Cell(s, {"foot_clearance_m"}, kMm, " mm"));
  row("ZMP margin, 2-D (min)", MarginCell(s, "signed"));
  row("ZMP margin, lateral (min)", MarginCell(s, "lateral"));
  row("ZMP margin, sagittal (min)", MarginCell(s, "sagittal"));
  row("samples with the ZMP inside the polygon",
      Cell(s, {"samples", "zmp_inside_polygon"}) + " of " + Cell(s, {"samples", "count"}));
  row("peak reaction, vertical / horizontal",
      Cell(s, {"peak_forces_N", "vertical"}, 1.0, " N") + " / " + Cell(s, {"peak_forces_N", "horizontal"}, 1.0, " N"));
  row("max friction coefficient", Cell(s, {"max_friction_coefficient"}));
  row("max |eq. 7 residual|", Cell(s, {"max_force_residual_N"}, 1.0, " N"));
  return rows;
}

ordered_json SolverRows(const ordered_json& solver) {
  ordered_json rows = ordered_json::array();
  for (const char* k : {"status", "solver", "algorithm", "iterations", "evaluations", "time_s", "objective",
                        "amplitude_rad", "phase_rad", "margin_m", "max_constraint_violation", "note"})
    if (solver.contains(k)) rows.push_back({k, Cell(solver, {k})});
  if (solver.contains("problem") && solver["problem"].is_object())
    for (const auto& [k, v] : solver["problem"].items()) rows.push_back({"problem." + k, Cell(solver["problem"], {k.c_str()})});
  // The 2-D balance: how far the body moves, how far the joints leave the recording.
  if (solver.contains("body_offset")) rows.push_back({"body offset (range)", Cell(solver, {"body_offset", "range_m"}, kMm, " mm")});
  const ordered_json& dev = solver.value("joint_deviation_from_recording", ordered_json());
  if (dev.is_array() && !dev.empty()) {
    const ordered_json* worst = &dev[0];
    for (const ordered_json& d : dev)
      if (d.value("max_rad", 0.0) > worst->value("max_rad", 0.0)) worst = &d;
    rows.push_back({"joint deviation from the recording (largest)",
                    fmt::format("{:.1f} deg ({}), RMS {:.1f} deg", worst->value("max_rad", 0.0) * kDeg,
                                worst->value("name", std::string("?")), worst->value("rms_rad", 0.0) * kDeg)});
  }
  if (solver.contains("joint_margins")) {
    rows.push_back({"joint position margin (min)", Cell(solver, {"joint_margins", "position_rad", "min"}, kDeg, " deg") +
                                                       " (" + Cell(solver, {"joint_margins", "position_rad", "joint"}) + ")"});
    rows.push_back({"joint speed margin to the drive limit (min)",
                    Cell(solver, {"joint_margins", "speed_rad_s", "min"}, kDeg, " deg/s") + " (" +
                        Cell(solver, {"joint_margins", "speed_rad_s", "joint"}) + ")"});
    rows.push_back({"joint torque margin to the effort limit (min)",
                    Cell(solver, {"joint_margins", "torque_nm", "min"}, 1.0, " N m") + " (" +
                        Cell(solver, {"joint_margins", "torque_nm", "joint"}) + ", " +
                        Cell(solver, {"joint_margins", "torque_nm", "torque"}, 1.0, " N m") + " of " +
                        Cell(solver, {"joint_margins", "torque_nm", "effort"}, 1.0, " N m") + ")"});
  }
  return rows;
}

// The optimizer's per-iteration history, if solver.json has one: an array of
// objects; every numeric field (or numeric array, element by element) is a
// line over the iteration (its "iteration" field, else its index), margins,
// sway parameters and the rest on separate plots.
std::vector<Figure> HistoryFigures(const ordered_json& solver) {
  const auto h = solver.find("history");
  if (h == solver.end() || !h->is_array() || h->empty()) return {};
  // The x axis: what one entry is (bipedgen optimize writes history_unit:
  // "iteration" for Ipopt, "evaluation" for NLopt, which has no iterations).
  static constexpr const char* kCounterKeys[] = {"iteration", "evaluation", "iter", "k"};
  const std::string unit =
      solver.contains("history_unit") && solver["history_unit"].is_string() ? solver["history_unit"].get<std::string>()
                                                                            : "iteration";
  std::map<std::string, std::vector<std::pair<double, double>>> lines;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < h->size(); ++i) {
    const ordered_json& e = (*h)[i];
    if (!e.is_object()) continue;
    double it = static_cast<double>(i);
    for (const char* key : kCounterKeys)
      if (e.contains(key) && e[key].is_number()) it = e[key].get<double>();
    for (const auto& [k, v] : e.items()) {
      if (std::find(std::begin(kCounterKeys), std::end(kCounterKeys), k) != std::end(kCounterKeys)) continue;
      const auto add = [&](const std::string& name, double value) {
        if (!lines.count(name)) order.push_back(name);
        lines[name].emplace_back(it, value);
      };
      if (v.is_number()) add(k, v.get<double>());
      if (v.is_array())
        for (std::size_t a = 0; a < v.size() && a < 8; ++a)
          if (v[a].is_number()) add(v.size() == 1 ? k : fmt::format("{}[{}]", k, a), v[a].get<double>());
    }
  }
  Figure margin{.id = "opt_margin", .group = "Optimizer", .title = "Optimizer progress: smallest margin per " + unit,
                .kind = "iterations", .x_label = unit, .y_label = "value (units as named)"};
  Figure sway{.id = "opt_sway", .group = "Optimizer", .title = "Optimizer progress: sway parameters per " + unit,
              .kind = "iterations", .x_label = unit, .y_label = "[rad]"};
  Figure other{.id = "opt_other", .group = "Optimizer", .title = "Optimizer progress: other quantities per " + unit,
               .kind = "iterations", .x_label = unit, .y_label = "value (units as named)"};
  static const char* kPalette[8] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  int n = 0;
  for (const std::string& name : order) {
    ordered_json pts = ordered_json::array();
    for (const auto& [x, y] : lines[name]) pts.push_back({x, y});
    ordered_json set = {{"label", name}, {"points", pts}, {"color", kPalette[n++ % 8]}, {"width", 1.5}};
    Figure& f = name.find("margin") != std::string::npos ? margin
                : (name.find("amplitude") != std::string::npos || name.find("phase") != std::string::npos) ? sway
                                                                                                          : other;
    f.inline_sets.push_back(set);
  }
  std::vector<Figure> figs;
  for (Figure* f : {&margin, &sway, &other}) {
    f->shade = "";
    if (!f->inline_sets.empty()) figs.push_back(*f);
  }
  return figs;
}

// The sole rectangles of the footholds as closed outlines, one dataset per
// leg, outlines separated by null points (gaps in the line).
ordered_json FootholdOutlines(const std::vector<Foothold>& holds, const RobotInfo& robot, int leg) {
  ordered_json pts = ordered_json::array();
  for (const Foothold& h : holds) {
    if (h.leg != leg) continue;
    const double a = robot.foot[leg].length / 2, b = robot.foot[leg].width / 2;
    const double c = std::cos(h.yaw), s = std::sin(h.yaw);
    const double corner[5][2] = {{a, b}, {-a, b}, {-a, -b}, {a, -b}, {a, b}};
    for (const auto& p : corner) pts.push_back({h.x + c * p[0] - s * p[1], h.y + s * p[0] + c * p[1]});
    pts.push_back(nullptr);
  }
  return {{"label", fmt::format("footholds {} (sole {:.0f} × {:.0f} mm)", kLeg[leg], robot.foot[leg].length * kMm,
                                robot.foot[leg].width * kMm)},
          {"points", pts},
          {"color", kLegColor[leg]},
          {"width", 1.5},
          {"fill", true}};
}

// The physics section: bipedgen simulate's sim.csv beside the plan. The time
// plots mark the fall, after which the simulation has no rows.
std::vector<Figure> SimFigures(const ReportInputs& in) {
  const SimulationRun& sim = *in.sim;
  const ordered_json& s = sim.summary;
  const std::vector<double>& t = in.run.At("t_s");
  std::optional<double> fall, x_max;
  std::string fell;
  if (s["verdict"] == "falls") {
    fall = s["fall"]["time_s"].get<double>();
    // The time axes end a quarter of the simulated time after the fall, not
    // at the plan's end, where the few simulated samples would be squeezed.
    x_max = std::min(t.back(), *fall + 0.25 * std::max(*fall - t.front(), (t.back() - t.front()) / 100));
    fell = fmt::format(" The walk falls at t = {:.3f} s (red line): the simulation ends there, the plan goes on to "
                       "{:.2f} s.",
                       *fall, t.back());
  }
  std::vector<Figure> f;
  for (int a = 0; a < 2; ++a) {
    Figure g{.id = fmt::format("sim_zmp_{}", kAxis[a]), .group = kSimGroup,
             .title = fmt::format("Planned ZMP and simulated CoP: {} in O", kAxis[a]),
             .y_label = fmt::format("{} in O [mm]", kAxis[a])};
    g.series.push_back({.label = fmt::format("{}_ZMP planned", kAxis[a]), .y = fmt::format("zmp_plan_{}_m", kAxis[a]),
                        .sy = kMm, .color = "#c0399b", .table = "sim", .width = 2.0});
    g.series.push_back({.label = fmt::format("{}_CoP simulated", kAxis[a]), .y = fmt::format("cop_{}_m", kAxis[a]),
                        .sy = kMm, .color = "#000000", .table = "sim", .mask = "cop_valid"});
    g.fall_s = fall;
    g.x_max = x_max;
    g.caption = "CoP: the centre of pressure of the soles' contact forces in MuJoCo, where a sole carries load; "
                "planned ZMP: the plan's, in the margins' form." + fell + " Grey bands: planned double support.";
    f.push_back(g);
  }
  {
    Figure g{.id = "sim_top", .group = kSimGroup, .title = "Top view in O: planned ZMP, simulated CoP and soles",
             .kind = "plane", .x_label = "x in O [m]", .y_label = "y in O [m]"};
    // Only the footholds the simulation reached, so the view is the simulated part of the walk.
    const double end = sim.table.At("t_s").back();
    std::vector<Foothold> reached;
    for (const Foothold& h : Footholds(in.run))
      if (h.t_begin <= end) reached.push_back(h);
    for (int j = 0; j < 2; ++j) g.inline_sets.push_back(FootholdOutlines(reached, in.robot, j));
    g.series.push_back({.label = "ZMP planned", .y = "zmp_plan_y_m", .color = "#c0399b", .table = "sim",
                        .x = "zmp_plan_x_m", .width = 2.0});
    g.series.push_back({.label = "CoP simulated", .y = "cop_y_m", .color = "#000000", .table = "sim", .x = "cop_x_m",
                        .mask = "cop_valid"});
    for (int j = 0; j < 2; ++j)
      g.series.push_back({.label = fmt::format("sole point S_{} simulated", kLeg[j]),
                          .y = fmt::format("sole_{}_y_m", kLeg[j]), .color = kLegColor[j], .dash = true,
                          .table = "sim", .x = fmt::format("sole_{}_x_m", kLeg[j]), .width = 1.0});
    g.markers.push_back({.label = "ZMP planned at t", .y = "zmp_plan_y_m", .color = "#c0399b", .table = "sim",
                         .x = "zmp_plan_x_m"});
    g.markers.push_back({.label = "CoP at t", .y = "cop_y_m", .color = "#000000", .table = "sim", .x = "cop_x_m",
                         .mask = "cop_valid"});
    g.equal_aspect = true;
    g.shade = "";
    g.caption = "Planned footholds the simulation reached, the plan's ZMP, the simulated CoP and the simulated sole "
                "points (dashed)." + fell;
    f.push_back(g);
  }
  {
    Figure g{.id = "sim_tilt", .group = kSimGroup, .title = "Tilt of the soles about x and y in MuJoCo",
             .y_label = "sole tilt [deg]", .y2_label = "trunk tilt from upright [deg]"};
    for (int j = 0; j < 2; ++j)
      for (int a = 0; a < 2; ++a)
        g.series.push_back({.label = fmt::format("sole {} about {} ({})", kLeg[j], kAxis[a], a ? "pitch" : "roll"),
                            .y = fmt::format("foot_tilt_{}_{}_rad", kLeg[j], kAxis[a]), .sy = kDeg,
                            .color = kLegColor[j], .dash = a == 1, .table = "sim"});
    g.series.push_back({.label = "trunk tilt (right axis)", .y = "trunk_tilt_rad", .sy = kDeg, .color = "#7f7f7f",
                        .table = "sim", .axis = "y2", .width = 1.0});
    g.fall_s = fall;
    g.x_max = x_max;
    g.caption = "Roll (about x) solid, pitch (about y) dashed; a flat sole reads 0." + fell;
    f.push_back(g);
  }
  const ordered_json& joints = s["joints"];
  for (int j = 0; j < 2; ++j) {
    Figure g{.id = fmt::format("sim_torque_{}", kLeg[j]), .group = kSimGroup,
             .title = fmt::format("Joint torques of the {} leg against their effort limits", j ? "right" : "left"),
             .y_label = "torque / effort limit [%]"};
    for (int k = 0; k < 6; ++k) {
      const std::string& name = in.robot.joint_names[6 * j + k];
      const ordered_json& effort = joints[6 * j + k]["effort_Nm"];
      Series x{.label = name, .y = name + "_torque_Nm", .color = kJointColor[k], .table = "sim"};
      if (effort.is_number()) {
        x.sy = 100.0 / effort.get<double>();
        x.label += fmt::format(" (limit {:.3g} N m)", effort.get<double>());
      } else {  // no limit to share: in N m on the right axis
        x.label += " [N m] (no effort limit; right axis)";
        x.dash = true;
        x.axis = "y2";
        g.y2_label = "torque [N m]";
      }
      g.series.push_back(x);
    }
    ordered_json limits = ordered_json::array();
    for (double level : {100.0, -100.0}) {
      if (!limits.empty()) limits.push_back(nullptr);
      limits.push_back(ordered_json::array({t.front(), level}));
      limits.push_back(ordered_json::array({t.back(), level}));
    }
    g.inline_sets.push_back(
        {{"label", "effort limit ±100 %"}, {"points", limits}, {"color", "#000000"}, {"dash", true}, {"width", 1.0}});
    g.fall_s = fall;
    g.x_max = x_max;
    g.caption = "Actuator torque in MuJoCo over the URDF's effort limit: the servos saturate at ±100 %." + fell;
    f.push_back(g);
  }
  return f;
}

std::vector<Figure> Figures(const ReportInputs& in) {
  std::vector<Figure> f;
  const bool unbalanced = in.unbalanced.has_value();
  const std::string form = ZmpForm(in.summary);
  const char* kNames[6] = {"θ1 hip yaw", "θ2 hip roll", "θ3 hip pitch", "θ4 knee", "θ5 ankle pitch", "θ6 ankle roll"};

  for (int rate = 0; rate < 2; ++rate) {
    Figure g{.id = rate ? "fig4b" : "fig4a", .group = "Fig. 4",
             .title = rate ? "Fig. 4b: joint speeds" : "Fig. 4a: joint angles",
             .y_label = rate ? "joint speed [deg/s]" : "joint angle [deg]"};
    for (int j = 0; j < 2; ++j)
      for (int k = 1; k <= 6; ++k)
        g.series.push_back({.label = fmt::format("{} {}", kNames[k - 1], kLeg[j]),
                            .y = Joint(j, k, rate ? "rad_s" : "rad"), .sy = kDeg, .color = kJointColor[k - 1],
                            .dash = j == 1});
    g.caption = "Left leg solid, right leg dashed. Grey bands: double support.";
    f.push_back(g);
  }
  if (unbalanced) {
    for (int a = 0; a < 2; ++a) {
      Figure g{.id = a ? "fig5b" : "fig5a", .group = "Fig. 5",
               .title = fmt::format("Fig. 5{}: {} of F_L and F_R in R without balancing", a ? "b" : "a", kAxis[a]),
               .y_label = fmt::format("{}_F in R [mm]", kAxis[a])};
      g.series = Legs(fmt::format("{}_F", kAxis[a]), [a](int j) { return Point(fmt::format("R_F_{}", kLeg[j]), a); },
                      kMm, "unbalanced");
      g.shade = "unbalanced";
      g.caption = "The same gait with th2 = th6 = 0 (no sway).";
      f.push_back(g);
    }
  }
  {
    Figure g{.id = "fig6", .group = "Fig. 6", .title = "Fig. 6: phases of the legs (0 support, 1 transfer)",
             .y_label = "phase [-]: 0 support, 1 transfer"};
    for (int j = 0; j < 2; ++j)
      g.series.push_back({.label = fmt::format("leg {}", kLeg[j]), .y = fmt::format("contact_{}", kLeg[j]), .sy = -1.0,
                          .color = kLegColor[j], .dash = j == 1, .oy = 1.0, .stepped = true, .width = j ? 2.0 : 3.5});
    g.caption = "A leg is in support while its foot carries load (contact); both in double support (grey).";
    f.push_back(g);
  }
  for (int b = unbalanced ? 0 : 1; b < 2; ++b) {
    const std::string table = b ? "run" : "unbalanced";
    Figure g{.id = b ? "fig7b" : "fig7a", .group = "Fig. 7",
             .title = b ? "Fig. 7b: path of F_R in the xz plane of R, with balancing"
                        : "Fig. 7a: path of F_R in the xz plane of R, without balancing",
             .kind = "path", .x_label = "x_FR in R [mm]", .y_label = "z_FR in R [mm]"};
    g.series.push_back({.label = "F_R path", .y = "R_F_R_z_m", .sy = kMm, .color = kLegColor[1], .table = table,
                        .x = "R_F_R_x_m", .sx = kMm});
    g.markers.push_back({.label = "F_R at t", .y = "R_F_R_z_m", .sy = kMm, .color = "#000000", .table = table,
                         .x = "R_F_R_x_m", .sx = kMm});
    g.shade = "";
    g.equal_aspect = true;
    f.push_back(g);
  }
  {
    Figure g{.id = "fig8", .group = "Fig. 8", .title = "Fig. 8: y of the F points in R with balancing",
             .y_label = "y_F in R [mm]"};
    g.series = Legs("y_F", [](int j) { return Point(fmt::format("R_F_{}", kLeg[j]), 1); }, kMm);
    f.push_back(g);
  }
  {
    Figure g{.id = "fig9a", .group = "Fig. 9", .title = "Fig. 9a: centre of gravity in R",
             .y_label = "x_CG, y_CG in R [mm]", .y2_label = "z_CG in R [mm]"};
    g.series.push_back({.label = "x_CG", .y = "R_CG_x_m", .sy = kMm, .color = "#1f77b4"});
    g.series.push_back({.label = "y_CG", .y = "R_CG_y_m", .sy = kMm, .color = "#2ca02c"});
    g.series.push_back({.label = "z_CG (right axis)", .y = "R_CG_z_m", .sy = kMm, .color = "#7f7f7f", .dash = true,
                        .axis = "y2"});
    f.push_back(g);
  }
  {
    Figure g{.id = "fig9b", .group = "Fig. 9", .title = "Fig. 9b: ZMP in R, eq. 5 (all point masses) and eq. 6 (CG only)",
             .y_label = "ZMP in R [mm]"};
    g.series.push_back({.label = "x_ZMP eq. 5", .y = "R_ZMP5_x_m", .sy = kMm, .color = "#1f77b4"});
    g.series.push_back({.label = "y_ZMP eq. 5", .y = "R_ZMP5_y_m", .sy = kMm, .color = "#2ca02c"});
    g.series.push_back({.label = "x_ZMP eq. 6", .y = "R_ZMP6_x_m", .sy = kMm, .color = "#1f77b4", .dash = true});
    g.series.push_back({.label = "y_ZMP eq. 6", .y = "R_ZMP6_y_m", .sy = kMm, .color = "#2ca02c", .dash = true});
    g.caption = fmt::format("Margins use {}.", form == "eq6" ? "eq. 6" : "eq. 5");
    f.push_back(g);
  }
  for (int p = 0; p < 2; ++p) {
    const std::string prefix = p ? "O_F_L" : "O_R";
    Figure g{.id = p ? "fig10b" : "fig10a", .group = "Fig. 10",
             .title = p ? "Fig. 10b: F_L in O" : "Fig. 10a: R (the body) in O",
             .y_label = "x, z in O [m]", .y2_label = "y in O [m]"};
    const std::string name = p ? "F_L" : "R";
    g.series.push_back({.label = "x_" + name, .y = Point(prefix, 0), .color = "#1f77b4"});
    g.series.push_back({.label = "z_" + name, .y = Point(prefix, 2), .color = "#7f7f7f"});
    g.series.push_back({.label = "y_" + name + " (right axis)", .y = Point(prefix, 1), .color = "#2ca02c", .dash = true,
                        .axis = "y2"});
    f.push_back(g);
  }
  for (int a = 0; a < 3; ++a) {
    Figure g{.id = fmt::format("fig11{}", "abc"[a]), .group = "Fig. 11",
             .title = fmt::format("Fig. 11{}: reaction force R_{} on both feet", "abc"[a], "XYZ"[a]),
             .y_label = fmt::format("R_{} [N]", "XYZ"[a])};
    g.series = Legs(fmt::format("R_{}", "XYZ"[a]), [a](int j) { return Point(fmt::format("reaction_{}", kLeg[j]), a, "N"); },
                    1.0);
    g.caption = "Reactions on the legs (positive up); components from eq. 10-11 in single support, eq. 16-17 in double.";
    f.push_back(g);
  }
  {
    Figure g{.id = "top", .group = "Top view", .title = "Top view in O: footholds, ZMP and CG paths",
             .kind = "plane", .x_label = "x in O [m]", .y_label = "y in O [m]"};
    const std::vector<Foothold> holds = Footholds(in.run);
    for (int j = 0; j < 2; ++j) g.inline_sets.push_back(FootholdOutlines(holds, in.robot, j));
    const bool eq6 = form == "eq6";
    g.series.push_back({.label = std::string("ZMP eq. 5") + (eq6 ? "" : " (margins)"), .y = "O_ZMP5_y_m",
                        .color = "#c0399b", .x = "O_ZMP5_x_m", .width = eq6 ? 1.0 : 2.0});
    g.series.push_back({.label = std::string("ZMP eq. 6") + (eq6 ? " (margins)" : ""), .y = "O_ZMP6_y_m",
                        .color = "#e69f00", .dash = true, .x = "O_ZMP6_x_m", .width = eq6 ? 2.0 : 1.0});
    g.series.push_back({.label = "CG", .y = "O_CG_y_m", .color = "#2ca02c", .x = "O_CG_x_m", .width = 1.0});
    const std::string zmp = eq6 ? "O_ZMP6" : "O_ZMP5";
    g.markers.push_back({.label = "ZMP at t", .y = zmp + "_y_m", .color = "#c0399b", .x = zmp + "_x_m"});
    g.markers.push_back({.label = "CG at t", .y = "O_CG_y_m", .color = "#2ca02c", .x = "O_CG_x_m"});
    g.equal_aspect = true;
    g.shade = "";
    g.caption = "Sole rectangles where each foot stands; the ZMP should stay inside the support polygon.";
    f.push_back(g);
  }
  {
    Figure g{.id = "margin", .group = "Margins", .title = "ZMP margin to the support polygon (positive inside)",
             .y_label = "margin [mm]"};
    g.series.push_back({.label = "2-D signed distance", .y = "margin_m", .sy = kMm, .color = "#000000", .width = 2.0});
    g.series.push_back({.label = "lateral", .y = "margin_lateral_m", .sy = kMm, .color = "#1f77b4"});
    g.series.push_back({.label = "sagittal", .y = "margin_sagittal_m", .sy = kMm, .color = "#ff7f0e", .dash = true});
    g.caption = fmt::format("ZMP of {} against the standing foot, or both soles' convex hull in double support.",
                            form == "eq6" ? "eq. 6" : "eq. 5");
    f.push_back(g);
  }
  {
    Figure g{.id = "springs", .group = "Springs and friction", .title = "Spring forces in the feet (eq. 21)",
             .y_label = "spring force [N]"};
    g.series = Legs("spring", [](int j) { return fmt::format("spring_{}_N", kLeg[j]); }, 1.0);
    f.push_back(g);
    Figure m{.id = "friction", .group = "Springs and friction",
             .title = "Least friction coefficients (eq. 22)", .y_label = "μ [-]"};
    m.series = Legs("μ", [](int j) { return fmt::format("mu_{}", kLeg[j]); }, 1.0);
    m.caption = "0 for a foot off the ground.";
    f.push_back(m);
  }
  if (in.sim)
    for (Figure& g : SimFigures(in)) f.push_back(g);
  if (in.solver)
    for (Figure& h : HistoryFigures(*in.solver)) f.push_back(h);
  return f;
}

}  // namespace

std::string ZmpForm(const ordered_json& summary) {
  const auto sway = summary.find("sway");
  if (sway != summary.end() && sway->is_object()) {
    const auto f = sway->find("zmp_form");
    if (f != sway->end() && f->is_string() && f->get<std::string>().rfind("eq6", 0) == 0) return "eq6";
  }
  return "eq5";
}

std::vector<std::string> RequiredRunColumns() {
  std::vector<std::string> c = {"t_s", "support_leg_0L_1R", "double_support", "contact_L", "contact_R"};
  for (int j = 0; j < 2; ++j) {
    for (int k = 1; k <= 6; ++k)
      for (const char* u : {"rad", "rad_s"}) c.push_back(Joint(j, k, u));
    for (int a = 0; a < 3; ++a) {
      for (int p = 1; p <= 6; ++p) c.push_back(Point(fmt::format("R_J{}_{}", p, kLeg[j]), a));
      c.push_back(Point(fmt::format("R_F_{}", kLeg[j]), a));
      c.push_back(Point(fmt::format("R_S_{}", kLeg[j]), a));
      c.push_back(Point(fmt::format("O_F_{}", kLeg[j]), a));
      c.push_back(Point(fmt::format("reaction_{}", kLeg[j]), a, "N"));
    }
    c.push_back(fmt::format("spring_{}_N", kLeg[j]));
    c.push_back(fmt::format("mu_{}", kLeg[j]));
  }
  for (const char* p : {"R_CG", "O_R", "O_CG", "O_ZMP5", "O_ZMP6"})
    for (int a = 0; a < 3; ++a) c.push_back(Point(p, a));
  for (const char* p : {"R_ZMP5", "R_ZMP6"})
    for (int a = 0; a < 2; ++a) c.push_back(Point(p, a));
  for (const char* m : {"margin_m", "margin_lateral_m", "margin_sagittal_m"}) c.push_back(m);
  return c;
}

std::vector<std::string> RequiredUnbalancedColumns() {
  std::vector<std::string> c = {"t_s", "double_support"};
  for (int j = 0; j < 2; ++j)
    for (int a = 0; a < 3; ++a) c.push_back(Point(fmt::format("R_F_{}", kLeg[j]), a));
  return c;
}

std::vector<Foothold> Footholds(const ColumnTable& run) {
  const std::vector<double>& t = run.At("t_s");
  const std::vector<double>& support = run.At("support_leg_0L_1R");
  std::vector<Foothold> holds;
  for (int j = 0; j < 2; ++j) {
    const std::vector<double>& contact = run.At(fmt::format("contact_{}", kLeg[j]));
    const auto col = [&](const std::string& name) -> const std::vector<double>& { return run.At(name); };
    const std::string leg = kLeg[j];
    const auto& Fx = col("O_F_" + leg + "_x_m");
    const auto& Fy = col("O_F_" + leg + "_y_m");
    const auto& rFx = col("R_F_" + leg + "_x_m");
    const auto& rFy = col("R_F_" + leg + "_y_m");
    const auto& rSx = col("R_S_" + leg + "_x_m");
    const auto& rSy = col("R_S_" + leg + "_y_m");
    const auto& yaw = col(Joint(j, 1, "rad"));
    for (std::size_t i = 0; i < t.size();) {
      if (contact[i] < 0.5) {
        ++i;
        continue;
      }
      std::size_t end = i;
      while (end < t.size() && contact[end] >= 0.5) ++end;
      // Where this leg is the support leg, its foot does not move in O.
      std::vector<std::size_t> standing;
      for (std::size_t k = i; k < end; ++k)
        if (std::lround(support[k]) == j) standing.push_back(k);
      const std::size_t at = standing.empty() ? (i + end - 1) / 2 : standing[standing.size() / 2];
      holds.push_back({.leg = j, .t_begin = t[i], .t_end = t[end - 1],
                       .x = Fx[at] + rSx[at] - rFx[at], .y = Fy[at] + rSy[at] - rFy[at], .yaw = yaw[at]});
      i = end;
    }
  }
  std::sort(holds.begin(), holds.end(), [](const Foothold& a, const Foothold& b) { return a.t_begin < b.t_begin; });
  return holds;
}

std::vector<std::pair<double, double>> DoubleSupportIntervals(const ColumnTable& table) {
  const std::vector<double>& t = table.At("t_s");
  const std::vector<double>& ds = table.At("double_support");
  std::vector<std::pair<double, double>> out;
  const std::size_t n = t.size();
  const auto half = [&](std::size_t a, std::size_t b) { return 0.5 * std::abs(t[b] - t[a]); };
  for (std::size_t i = 0; i < n;) {
    if (ds[i] < 0.5) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < n && ds[end] >= 0.5) ++end;
    const double lo = i > 0 ? t[i] - half(i - 1, i) : t[i];
    const double hi = end < n ? t[end - 1] + half(end - 1, end) : t[end - 1];
    out.emplace_back(lo, hi);
    i = end;
  }
  return out;
}

nlohmann::ordered_json FigureSpecs(const ReportInputs& in) {
  ordered_json figs = ordered_json::array();
  for (const Figure& f : Figures(in)) figs.push_back(ToJson(f));
  return figs;
}

nlohmann::ordered_json PageData(const ReportInputs& in) {
  ordered_json j;
  j["meta"] = {{"generator", in.generator},
               {"origin", in.origin},
               {"robot", in.robot.name},
               {"zmp_form", ZmpForm(in.summary)},
               {"has_unbalanced", in.unbalanced.has_value()},
               {"has_solver", in.solver.has_value()},
               {"has_history", in.solver && in.solver->contains("history") && (*in.solver)["history"].is_array() &&
                                   !(*in.solver)["history"].empty()}};
  j["summary_rows"] = SummaryRows(in);
  j["solver_rows"] = in.solver ? SolverRows(*in.solver) : ordered_json(nullptr);
  j["notes"] = in.notes;
  ordered_json feet = ordered_json::array();
  for (const FootSize& f : in.robot.foot) feet.push_back({{"length_m", f.length}, {"width_m", f.width}});
  j["robot"] = {{"name", in.robot.name}, {"joint_names", in.robot.joint_names}, {"foot", feet}};
  ordered_json holds = ordered_json::array();
  for (const Foothold& h : Footholds(in.run))
    holds.push_back({{"leg", h.leg}, {"t_begin_s", h.t_begin}, {"t_end_s", h.t_end}, {"x_m", h.x}, {"y_m", h.y},
                     {"yaw_rad", h.yaw}});
  j["footholds"] = holds;
  const auto intervals = [](const ColumnTable& t) {
    ordered_json a = ordered_json::array();
    for (const auto& [lo, hi] : DoubleSupportIntervals(t)) a.push_back({lo, hi});
    return a;
  };
  j["double_support"] = {{"run", intervals(in.run)}};
  if (in.unbalanced) j["double_support"]["unbalanced"] = intervals(*in.unbalanced);
  const auto table = [](const ColumnTable& t) {
    ordered_json cols = ordered_json::object();
    for (const std::string& n : t.names) cols[n] = t.columns.at(n);
    return ordered_json{{"source", t.source}, {"rows", t.rows()}, {"columns", cols}};
  };
  j["tables"] = {{"run", table(in.run)}};
  if (in.unbalanced) j["tables"]["unbalanced"] = table(*in.unbalanced);
  if (in.sim) j["tables"]["sim"] = table(in.sim->table);
  j["figures"] = FigureSpecs(in);
  if (in.sim) j["sim"] = SimulationCard(*in.sim);
  return j;
}

}  // namespace bipedgen::app::report
