#include <bipedgen/optimize/sway_output.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bipedgen::optimize {
namespace {

using nlohmann::ordered_json;

std::string Symbol(int i) { return fmt::format("th{}{}", i < 6 ? "L" : "R", i % 6 + 1); }

const char* Name(SwayObjective o) { return o == SwayObjective::kMaxMargin ? "max-margin" : "min-amplitude"; }
const char* Name(SupportPolygon p) { return p == SupportPolygon::kLateral ? "lateral" : "full"; }
const char* Name(runtime::ZmpForm f) { return f == runtime::ZmpForm::kPointMasses ? "eq5" : "eq6"; }

ordered_json ReportJson(const SolveReport& r) {
  ordered_json j;
  j["status"] = ToString(r.status);
  j["solver"] = r.solver;
  j["algorithm"] = r.algorithm;
  j["raw_code"] = r.raw_code;
  j["raw_message"] = r.raw_message;
  j["note"] = r.note;
  j["iterations"] = r.iterations >= 0 ? ordered_json(r.iterations) : ordered_json(nullptr);
  j["evaluations"] = r.evaluations;
  j["time_s"] = r.seconds;
  j["objective"] = r.objective;
  j["max_constraint_violation"] = r.max_violation;
  return j;
}

// The starts tried, in order, and the one whose solution is reported.
ordered_json MultiStartJson(const MultiStartReport& m) {
  ordered_json starts = ordered_json::array();
  for (const SwayStart& t : m.starts)
    starts.push_back({{"start_amplitude_rad", t.start_amplitude},
                      {"start_phase_rad", t.start_phase},
                      {"status", ToString(t.status)},
                      {"margin_m", t.margin},
                      {"amplitude_rad", t.amplitude},
                      {"phase_rad", t.phase},
                      {"iterations", t.iterations >= 0 ? ordered_json(t.iterations) : ordered_json(nullptr)},
                      {"evaluations", t.evaluations},
                      {"time_s", t.seconds}});
  return {{"problem", m.problem},
          {"scan", {{"amplitude_rad", m.scan.amplitude}, {"phase_rad", m.scan.phase}, {"margin_m", m.scan.margin}}},
          {"starts_tried", m.starts.size()},
          {"best_start", m.best},
          {"best_is_the_given_start", m.best == 0},
          {"time_s", m.seconds},
          {"starts", starts}};
}

ordered_json SolutionJson(const SwaySolution& s) {
  ordered_json j = ReportJson(s.report);
  j["amplitude_rad"] = s.sway.amplitude;
  j["phase_rad"] = s.sway.phase;
  j["margin_m"] = s.margin;
  ordered_json worst = ordered_json::array();
  for (const WorstSample& w : s.worst) {
    worst.push_back({{"sample", w.index},
                     {"t_s", w.t},
                     {"margin_m", w.margin},
                     {"support", w.support == model::Side::kLeft ? "L" : "R"},
                     {"double_support", w.double_support}});
    if (!w.limited_by.empty()) worst.back()["limited_by"] = w.limited_by;
  }
  j["worst_samples"] = worst;
  j["problem_size"] = {{"variables", s.variables},
                       {"constraints", s.constraints},
                       {"jacobian_nonzeros", s.jacobian_nonzeros}};
  if (s.feasibility) j["feasibility_phase"] = ReportJson(*s.feasibility);
  if (s.multi_start) j["multi_start"] = MultiStartJson(*s.multi_start);
  // The progress, one entry per iteration (Ipopt) or evaluation (NLopt); the
  // margin is the gait's smallest at that point, not the solver's variable.
  const std::string unit(ToString(s.report.history_unit));
  j["history_unit"] = unit;
  ordered_json history = ordered_json::array();
  for (const SwayIterate& h : s.history)
    history.push_back({{unit, h.index},
                       {"working_set_round", h.round},
                       {"objective", h.objective},
                       {"margin_m", h.margin},
                       {"amplitude_rad", h.amplitude},
                       {"phase_rad", h.phase}});
  j["history"] = history;
  return j;
}

}  // namespace

std::string TrajectoryCsv(const runtime::Workspace& ws, const JointNames& names) {
  std::string out = "t_s";
  for (const auto& n : names) out += "," + n + "_rad";
  for (const auto& n : names) out += "," + n + "_rad_s";
  out += "\n";
  for (const runtime::SampleResult& r : ws.samples) {
    out += fmt::format("{}", r.t);
    for (double q : r.q) out += fmt::format(",{}", q);
    for (double qd : r.qd) out += fmt::format(",{}", qd);
    out += "\n";
  }
  return out;
}

std::string TrajectoryJson(const runtime::Workspace& ws, const JointNames& names) {
  ordered_json j;
  std::vector<double> t;
  for (const auto& r : ws.samples) t.push_back(r.t);
  j["time_unit"] = "s";
  j["time"] = t;
  ordered_json joints = ordered_json::array();
  for (int i = 0; i < runtime::kJointCount; ++i) {
    std::vector<double> q, qd;
    for (const auto& r : ws.samples) q.push_back(r.q[i]), qd.push_back(r.qd[i]);
    joints.push_back({{"name", names[i]},
                      {"symbol", Symbol(i)},
                      {"position_unit", "rad"},
                      {"position", q},
                      {"velocity_unit", "rad/s"},
                      {"velocity", qd}});
  }
  j["joints"] = joints;
  return j.dump(1) + "\n";
}

std::string MarginsCsv(const runtime::Workspace& ws) {
  std::string out = "t_s,margin_lateral_m,margin_sagittal_m,margin_2d_m,support_leg_0L_1R,double_support\n";
  for (const runtime::SampleResult& r : ws.samples)
    out += fmt::format("{},{},{},{},{},{}\n", r.t, r.margin_lateral, r.margin_sagittal, r.margin,
                       model::SideIndex(r.support),
                       r.double_support ? 1 : 0);
  return out;
}

LateralRanges ComputeLateralRanges(const runtime::Workspace& ws, runtime::ZmpForm form) {
  LateralRanges l;
  double line = 0.0;
  for (const auto& r : ws.samples) line += 0.5 * (r.O_F[0].y + r.O_F[1].y);
  line /= static_cast<double>(std::max<std::size_t>(1, ws.samples.size()));
  constexpr double kBig = std::numeric_limits<double>::infinity();
  l.zmp_min = kBig, l.zmp_max = -kBig;
  l.f_min = {kBig, kBig}, l.f_max = {-kBig, -kBig};
  for (const auto& r : ws.samples) {
    const double z = (form == runtime::ZmpForm::kPointMasses ? r.O_zmp5.y : r.O_zmp6.y) - line;
    l.zmp_min = std::min(l.zmp_min, z), l.zmp_max = std::max(l.zmp_max, z);
    for (int j = 0; j < 2; ++j)
      l.f_min[j] = std::min(l.f_min[j], r.O_F[j].y - line), l.f_max[j] = std::max(l.f_max[j], r.O_F[j].y - line);
  }
  return l;
}

JointDeviation ComputeJointDeviation(const runtime::GaitPlan& plan, const runtime::Workspace& ws) {
  JointDeviation d;
  const std::size_t n = ws.samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    double qr[runtime::kJointCount], qd[runtime::kJointCount], qdd[runtime::kJointCount];
    if (plan.floor == runtime::Floor::kFlat)
      std::copy(plan.flat.recorded_q[i].begin(), plan.flat.recorded_q[i].end(), qr);
    else
      plan.joints.Evaluate(ws.samples[i].t, qr, qd, qdd);
    for (int j = 0; j < runtime::kJointCount; ++j) {
      const double e = ws.samples[i].q[j] - qr[j];
      d.rms[j] += e * e;
      d.max[j] = std::max(d.max[j], std::abs(e));
    }
  }
  for (double& r : d.rms) r = std::sqrt(r / static_cast<double>(std::max<std::size_t>(1, n)));
  return d;
}

JointMargins ComputeJointMargins(const runtime::GaitPlan& plan, const runtime::Workspace& ws) {
  JointMargins m;
  m.position = m.speed = std::numeric_limits<double>::infinity();
  const double v = plan.drive_speed_limit > 0.0 ? plan.drive_speed_limit : std::numeric_limits<double>::infinity();
  for (const runtime::SampleResult& r : ws.samples)
    for (int j = 0; j < runtime::kJointCount; ++j) {
      const double p = std::min(r.q[j] - plan.joint_lower[j], plan.joint_upper[j] - r.q[j]);
      if (p < m.position) m.position = p, m.position_joint = j, m.position_t = r.t;
      const double s = v - std::abs(r.qd[j]);
      if (s < m.speed) m.speed = s, m.speed_joint = j, m.speed_t = r.t;
    }
  m.torque = runtime::ComputeTorqueMargin(plan, ws);
  return m;
}

std::string SolverJson(const SolverReportInputs& in) {
  const SwayOptimization& r = in.result;
  const SwayProblemOptions& p = in.options.problem;
  ordered_json j = SolutionJson(r.optimum);
  j["problem"] = {{"objective", Name(p.objective)},
                  {"polygon", Name(p.polygon)},
                  {"zmp_form", Name(p.form)},
                  {"per_step", p.per_step},
                  {"required_margin_m", p.required_margin},
                  {"start_amplitude_rad", p.start_amplitude},
                  {"start_phase_rad", p.start_phase},
                  {"phase_fixed", p.fix_phase},
                  {"balance", p.offset_spacing > 0.0 ? "2d" : "lateral"}};
  if (p.offset_spacing > 0.0) {
    j["problem"]["offset_knot_spacing_max_s"] = p.offset_spacing;
    j["problem"]["offset_weight_per_m"] = p.offset_weight;
    j["problem"]["offset_smoothing_s3_per_m"] = p.offset_smoothing;
    j["problem"]["offset_room_m"] = in.plan.offset_room;
  }
  const runtime::OffsetSpline& b = r.optimum.offset;
  if (!b.empty()) {
    double lo = 0, hi = 0;
    for (const runtime::SampleResult& s : in.ws.samples) {
      const double v = b.Evaluate(s.t).b;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    j["body_offset"] = {{"t_begin_s", b.t_begin()},
                        {"spacing_s", b.spacing()},
                        {"range_m", {lo, hi}},
                        {"x_m", std::vector<double>(b.coefficients().begin(), b.coefficients().end())}};
  }
  if (r.from_paper_start) j["from_paper_phase_start"] = SolutionJson(*r.from_paper_start);
  if (r.paper_phase) {
    ordered_json pp = SolutionJson(*r.paper_phase);
    pp["what"] = "the paper's phase: delta fixed at 0, amplitude optimised for the largest lateral margin";
    j["paper_phase"] = pp;
  }
  // From the analysis of the optimum (runtime::Analyze): the margins of every
  // kind, whatever the problem constrained.
  const auto lowest = [&](auto member) {
    const auto it = std::min_element(in.ws.samples.begin(), in.ws.samples.end(),
                                     [&](const auto& a, const auto& b) { return a.*member < b.*member; });
    return ordered_json{{"min_m", (*it).*member}, {"t_s", it->t}};
  };
  if (!in.ws.samples.empty()) {
    j["analysis_margins"] = {{"lateral", lowest(&runtime::SampleResult::margin_lateral)},
                             {"sagittal", lowest(&runtime::SampleResult::margin_sagittal)},
                             {"two_d", lowest(&runtime::SampleResult::margin)}};
    const LateralRanges l = ComputeLateralRanges(in.ws, p.form);
    j["lateral_ranges_about_walking_line_m"] = {{"zmp", {l.zmp_min, l.zmp_max}},
                                                {"F_L", {l.f_min[0], l.f_max[0]}},
                                                {"F_R", {l.f_min[1], l.f_max[1]}}};
    const JointDeviation d = ComputeJointDeviation(in.plan, in.ws);
    ordered_json dev = ordered_json::array();
    for (int k = 0; k < runtime::kJointCount; ++k)
      dev.push_back({{"name", in.names[k]}, {"symbol", Symbol(k)}, {"rms_rad", d.rms[k]}, {"max_rad", d.max[k]}});
    j["joint_deviation_from_recording"] = dev;
    const JointMargins jm = ComputeJointMargins(in.plan, in.ws);
    j["joint_margins"] = {
        {"position_rad", {{"min", jm.position}, {"joint", in.names[jm.position_joint]}, {"t_s", jm.position_t}}},
        {"speed_rad_s", {{"min", jm.speed}, {"joint", in.names[jm.speed_joint]}, {"t_s", jm.speed_t}}},
        {"torque_nm",
         {{"min", jm.torque.margin},
          {"joint", in.names[jm.torque.joint]},
          {"t_s", jm.torque.t},
          {"torque", jm.torque.torque},
          {"effort", in.plan.joint_effort[jm.torque.joint]},
          {"peak_per_joint", jm.torque.peak}}}};
  }
  return j.dump(2) + "\n";
}

}  // namespace bipedgen::optimize
