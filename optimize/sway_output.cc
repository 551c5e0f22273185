#include "optimize/sway_output.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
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

ordered_json SolutionJson(const SwaySolution& s) {
  ordered_json j = ReportJson(s.report);
  j["amplitude_rad"] = s.sway.amplitude;
  j["phase_rad"] = s.sway.phase;
  j["margin_m"] = s.margin;
  ordered_json worst = ordered_json::array();
  for (const WorstSample& w : s.worst)
    worst.push_back({{"sample", w.index},
                     {"t_s", w.t},
                     {"margin_m", w.margin},
                     {"support", w.support == 0 ? "L" : "R"},
                     {"double_support", w.double_support}});
  j["worst_samples"] = worst;
  j["problem_size"] = {{"variables", s.variables},
                       {"constraints", s.constraints},
                       {"jacobian_nonzeros", s.jacobian_nonzeros}};
  if (s.feasibility) j["feasibility_phase"] = ReportJson(*s.feasibility);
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
    out += fmt::format("{},{},{},{},{},{}\n", r.t, r.margin_lateral, r.margin_sagittal, r.margin, r.support,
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
                  {"phase_fixed", p.fix_phase}};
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
  }
  return j.dump(2) + "\n";
}

}  // namespace bipedgen::optimize
