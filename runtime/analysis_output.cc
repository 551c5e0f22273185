#include <bipedgen/runtime/analysis_output.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>


namespace bipedgen::runtime {
namespace {

using nlohmann::ordered_json;
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr const char* kLeg[2] = {"L", "R"};

struct Column {
  std::string name;
  std::function<double(const SampleResult&)> value;
};

void AddPoint(std::vector<Column>& c, const std::string& prefix, const std::string& unit,
              std::function<const Point3&(const SampleResult&)> get) {
  c.push_back({prefix + "_x_" + unit, [get](const SampleResult& r) { return get(r).x; }});
  c.push_back({prefix + "_y_" + unit, [get](const SampleResult& r) { return get(r).y; }});
  c.push_back({prefix + "_z_" + unit, [get](const SampleResult& r) { return get(r).z; }});
}

std::vector<Column> Columns() {
  std::vector<Column> c;
  c.push_back({"t_s", [](const SampleResult& r) { return r.t; }});
  c.push_back({"support_leg_0L_1R", [](const SampleResult& r) { return double(model::SideIndex(r.support)); }});
  c.push_back({"double_support", [](const SampleResult& r) { return double(r.double_support); }});
  for (int j = 0; j < 2; ++j)
    c.push_back({fmt::format("contact_{}", kLeg[j]), [j](const SampleResult& r) { return double(r.contact[j]); }});
  static const char* kJoint[6] = {"1", "2", "3", "4", "5", "6"};
  for (int i = 0; i < kJointCount; ++i) {
    const std::string n = fmt::format("th{}{}", kLeg[i / 6], kJoint[i % 6]);
    c.push_back({n + "_rad", [i](const SampleResult& r) { return r.q[i]; }});
    c.push_back({n + "_rad_s", [i](const SampleResult& r) { return r.qd[i]; }});
    c.push_back({n + "_rad_s2", [i](const SampleResult& r) { return r.qdd[i]; }});
  }
  for (int j = 0; j < 2; ++j) {
    AddPoint(c, fmt::format("R_F_{}", kLeg[j]), "m", [j](const SampleResult& r) -> const Point3& { return r.F[j]; });
    AddPoint(c, fmt::format("R_S_{}", kLeg[j]), "m", [j](const SampleResult& r) -> const Point3& { return r.S[j]; });
  }
  for (int j = 0; j < 2; ++j)
    for (int p = 0; p < 6; ++p)
      AddPoint(c, fmt::format("R_J{}_{}", p + 1, kLeg[j]), "m",
               [j, p](const SampleResult& r) -> const Point3& { return r.skeleton[j][p]; });
  AddPoint(c, "R_CG", "m", [](const SampleResult& r) -> const Point3& { return r.cg; });
  AddPoint(c, "O_vCG", "m_s", [](const SampleResult& r) -> const Point3& { return r.v_cg; });
  AddPoint(c, "O_aCG", "m_s2", [](const SampleResult& r) -> const Point3& { return r.a_cg; });
  c.push_back({"R_ZMP5_x_m", [](const SampleResult& r) { return r.zmp5.x; }});
  c.push_back({"R_ZMP5_y_m", [](const SampleResult& r) { return r.zmp5.y; }});
  c.push_back({"R_ZMP6_x_m", [](const SampleResult& r) { return r.zmp6.x; }});
  c.push_back({"R_ZMP6_y_m", [](const SampleResult& r) { return r.zmp6.y; }});
  AddPoint(c, "O_R", "m", [](const SampleResult& r) -> const Point3& { return r.O_R; });
  for (int j = 0; j < 2; ++j)
    AddPoint(c, fmt::format("O_F_{}", kLeg[j]), "m", [j](const SampleResult& r) -> const Point3& { return r.O_F[j]; });
  AddPoint(c, "O_CG", "m", [](const SampleResult& r) -> const Point3& { return r.O_cg; });
  AddPoint(c, "O_ZMP5", "m", [](const SampleResult& r) -> const Point3& { return r.O_zmp5; });
  AddPoint(c, "O_ZMP6", "m", [](const SampleResult& r) -> const Point3& { return r.O_zmp6; });
  c.push_back({"margin_m", [](const SampleResult& r) { return r.margin; }});
  c.push_back({"margin_lateral_m", [](const SampleResult& r) { return r.margin_lateral; }});
  c.push_back({"margin_sagittal_m", [](const SampleResult& r) { return r.margin_sagittal; }});
  for (int j = 0; j < 2; ++j) {
    AddPoint(c, fmt::format("reaction_{}", kLeg[j]), "N",
             [j](const SampleResult& r) -> const Point3& { return r.reaction[j]; });
    AddPoint(c, fmt::format("R_contact_{}", kLeg[j]), "m",
             [j](const SampleResult& r) -> const Point3& { return r.contact_point[j]; });
    c.push_back({fmt::format("reaction_moment_x_{}_Nm", kLeg[j]),
                 [j](const SampleResult& r) { return r.reaction_moment_x[j]; }});
    c.push_back({fmt::format("reaction_moment_y_{}_Nm", kLeg[j]),
                 [j](const SampleResult& r) { return r.reaction_moment_y[j]; }});
    c.push_back({fmt::format("contact_point_valid_{}", kLeg[j]),
                 [j](const SampleResult& r) { return double(r.contact_point_valid[j]); }});
    c.push_back({fmt::format("spring_{}_N", kLeg[j]), [j](const SampleResult& r) { return r.spring[j]; }});
    c.push_back({fmt::format("mu_{}", kLeg[j]), [j](const SampleResult& r) { return r.mu[j]; }});
  }
  c.push_back({"in_domain", [](const SampleResult& r) { return double(r.in_domain); }});
  c.push_back({"force_residual_N", [](const SampleResult& r) { return r.force_residual; }});
  return c;
}

}  // namespace

std::string AnalysisCsv(const GaitPlan& /*plan*/, const Workspace& ws) {
  const std::vector<Column> cols = Columns();
  std::string s;
  for (std::size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i].name;
  s += '\n';
  for (const SampleResult& r : ws.samples) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i) s += ',';
      s += fmt::format("{}", cols[i].value(r));
    }
    s += '\n';
  }
  return s;
}

std::vector<std::string> AnalysisColumnNames() {
  std::vector<std::string> names;
  for (const Column& c : Columns()) names.push_back(c.name);
  return names;
}

void AnalysisTable(const Workspace& ws, double* out) {
  const std::vector<Column> cols = Columns();
  for (const SampleResult& r : ws.samples)
    for (const Column& c : cols) *out++ = c.value(r);
}

std::string AnalysisSummaryJson(const SummaryInputs& in) {
  const GaitPlan& plan = in.plan;
  const std::vector<SampleResult>& S = in.ws.samples;
  ordered_json j;
  const TimeScale& ts = plan.joints.scale;
  j["time_scale"] = {{"mode", ts.mode == TimeScaleMode::kDriveLimit ? "drive_limit" : "fixed_per_sample"},
                     {"factor", ts.factor},
                     {"seconds_per_recorded_sample", ts.seconds_per_sample},
                     {"peak_joint_speed_deg_s", ts.peak_speed * kDeg},
                     {"peak_joint", ts.peak_joint < 0 ? std::string() : fmt::format("th{}{}", ts.peak_joint < 6 ? "L" : "R", ts.peak_joint % 6 + 1)},
                     {"peak_time_s", ts.peak_time},
                     {"robot_duration_s", plan.joints.t_end - plan.joints.t_begin}};
  j["sway"] = {{"amplitude_rad", in.sway.amplitude},
               {"phase_rad", in.sway.phase},
               {"zmp_form", in.form == ZmpForm::kPointMasses ? "eq5_point_masses" : "eq6_cg_only"}};
  if (!plan.body_offset.empty()) {
    const OffsetSpline& b = plan.body_offset;
    j["sway"]["body_offset"] = {{"what", "the body's forward offset over the feet, b(t) = sum_k x_m[k] B_k(t): a uniform "
                                 "cubic B-spline from t_begin_s with knots spacing_s apart"},
                        {"t_begin_s", b.t_begin()},
                        {"spacing_s", b.spacing()},
                        {"x_m", std::vector<double>(b.coefficients().begin(), b.coefficients().end())}};
  }

  // Steps: footholds in O at each change of support.
  std::vector<double> footholds_x;
  int steps = 0;
  for (std::size_t i = 0; i < S.size(); ++i)
    if (i == 0 || S[i].support != S[i - 1].support) {
      footholds_x.push_back(S[i].O_F[model::SideIndex(S[i].support)].x);
      if (i > 0) ++steps;
    }
  std::vector<double> step_lengths;
  for (std::size_t k = 1; k < footholds_x.size(); ++k) step_lengths.push_back(footholds_x[k] - footholds_x[k - 1]);
  ordered_json windows = ordered_json::array();
  for (const DoubleSupportWindow& w : plan.phases.windows)
    windows.push_back({{"t_begin_s", w.t_begin}, {"t_end_s", w.t_end}, {"next_support", w.next == model::Side::kLeft ? "L" : "R"}});
  ordered_json touches = ordered_json::array();
  for (const BriefTouch& b : plan.phases.touches)
    touches.push_back({{"t_begin_s", b.t_begin}, {"t_end_s", b.t_end}, {"foot", b.side == model::Side::kLeft ? "L" : "R"}});
  j["phases"] = {{"support_changes", steps},
                 {"double_support_windows", windows},
                 {"brief_touches", touches},
                 {"step_lengths_m", step_lengths}};

  double clearance = 0.0, zmin = 1e300, zmax = -1e300;
  for (const SampleResult& r : S) {
    for (int k = 0; k < 2; ++k) clearance = std::max(clearance, r.O_F[k].z - plan.biped.sole_depth[k]);
    zmin = std::min(zmin, r.O_R.z);
    zmax = std::max(zmax, r.O_R.z);
  }
  j["foot_clearance_m"] = clearance;
  j["body_height_m"] = {{"min", zmin}, {"max", zmax}};

  ordered_json speeds = ordered_json::object();
  static const char* kRole[6] = {"hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"};
  for (int q = 0; q < kJointCount; ++q) {
    double m = 0.0;
    for (const SampleResult& r : S) m = std::max(m, std::abs(r.qd[q]));
    speeds[fmt::format("{}_{}", kLeg[q / 6], kRole[q % 6])] = m * kDeg;
  }
  j["max_joint_speed_deg_s"] = speeds;

  const auto worst = [&](auto get) {
    std::size_t at = 0;
    for (std::size_t i = 1; i < S.size(); ++i)
      if (get(S[i]) < get(S[at])) at = i;
    return ordered_json{{"min_m", get(S[at])}, {"t_s", S[at].t}, {"support", kLeg[model::SideIndex(S[at].support)]},
                        {"double_support", S[at].double_support}};
  };
  j["zmp_margin"] = {{"signed", worst([](const SampleResult& r) { return r.margin; })},
                     {"lateral", worst([](const SampleResult& r) { return r.margin_lateral; })},
                     {"sagittal", worst([](const SampleResult& r) { return r.margin_sagittal; })}};
  int inside = 0, lateral_inside = 0, out_of_domain = 0, guarded = 0;
  double peak_z = 0, peak_h = 0, max_mu = 0, max_residual = 0;
  for (const SampleResult& r : S) {
    inside += r.margin > 0;
    lateral_inside += r.margin_lateral > 0;
    out_of_domain += !r.in_domain;
    for (int k = 0; k < 2; ++k) {
      peak_z = std::max(peak_z, r.reaction[k].z);
      peak_h = std::max(peak_h, std::hypot(r.reaction[k].x, r.reaction[k].y));
      max_mu = std::max(max_mu, r.mu[k]);
      guarded += r.double_support && !r.contact_point_valid[k];
    }
    max_residual = std::max(max_residual, r.force_residual);
  }
  j["samples"] = {{"count", S.size()},
                  {"zmp_inside_polygon", inside},
                  {"zmp_inside_lateral_extent", lateral_inside},
                  {"outside_kernel_domain", out_of_domain},
                  {"guarded_contact_points", guarded}};
  j["peak_forces_N"] = {{"vertical", peak_z}, {"horizontal", peak_h}};
  j["max_friction_coefficient"] = max_mu;
  j["max_force_residual_N"] = max_residual;
  return j.dump(2) + "\n";
}

}  // namespace bipedgen::runtime
