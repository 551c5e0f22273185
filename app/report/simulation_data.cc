// bipedgen simulate's files as the report reads them: what they must hold
// (checked before anything is drawn, so a broken file is a bad input naming
// it, not a page with holes), whether they belong to the run, and the
// verdict card.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <bipedgen/app/report/report_data.h>
#include <bipedgen/model/input_error.h>

namespace bipedgen::app::report {
namespace {

using nlohmann::ordered_json;

constexpr double kMm = 1000.0;
constexpr const char* kLeg[2] = {"L", "R"};
constexpr const char* kAxis[3] = {"x", "y", "z"};

[[noreturn]] void NotSimulate(const std::string& where, const std::string& expected, const std::string& got) {
  throw InputError({.what = "not the output of bipedgen simulate",
                    .where = where,
                    .expected = expected,
                    .got = got,
                    .hint = "run bipedgen simulate --from <the run's folder> again: it writes sim.csv and sim.json "
                            "together"});
}

enum class Type { kNumber, kString, kObject, kArray };
const char* TypeName(Type t) {
  switch (t) {
    case Type::kNumber: return "a number";
    case Type::kString: return "a string";
    case Type::kObject: return "an object";
    case Type::kArray: return "an array";
  }
  return "";
}
bool Is(const ordered_json& j, Type t) {
  switch (t) {
    case Type::kNumber: return j.is_number();
    case Type::kString: return j.is_string();
    case Type::kObject: return j.is_object();
    case Type::kArray: return j.is_array();
  }
  return false;
}

// sim.json's keys, named in messages by their path from the root ("fall.time_s").
class JsonReader {
 public:
  explicit JsonReader(const std::string& source) : source_(source) {}

  std::string Where(const std::string& path) const { return fmt::format("{}: key {}", source_, path); }

  // parent[key] of the type; or_null admits null as well.
  const ordered_json& Get(const ordered_json& parent, const std::string& parent_path, const std::string& key, Type type,
                          bool or_null = false) const {
    const std::string path = parent_path.empty() ? key : parent_path + "." + key;
    if (!parent.is_object() || !parent.contains(key)) NotSimulate(Where(path), TypeName(type), "no such key");
    const ordered_json& v = parent[key];
    if (!(Is(v, type) || (or_null && v.is_null())))
      NotSimulate(Where(path), std::string(TypeName(type)) + (or_null ? " or null" : ""), v.dump());
    return v;
  }

 private:
  const std::string& source_;
};

void CheckFlags(const ColumnTable& table, const char* name) {
  const std::vector<double>& v = table.At(name);
  for (std::size_t r = 0; r < v.size(); ++r)
    if (v[r] != 0.0 && v[r] != 1.0)
      NotSimulate(fmt::format("{}: column {} row {}", table.source, name, r + 1), "0 or 1", fmt::format("{}", v[r]));
}

std::string Mm(double m) { return fmt::format("{:.1f} mm", m * kMm); }

std::string CopRow(const ordered_json& support) {
  const ordered_json &x = support["x"], &y = support["y"];
  const double samples = std::max(x["samples"].get<double>(), y["samples"].get<double>());
  if (samples <= 0) return "no samples with a loaded sole";
  return fmt::format("RMS x {}, y {}; max x {}, y {} ({:.0f} samples)", Mm(x["rms"].get<double>()),
                     Mm(y["rms"].get<double>()), Mm(x["max"].get<double>()), Mm(y["max"].get<double>()), samples);
}

// An optional engine detail, "—" where sim.json does not have it.
std::string EngineDetail(const ordered_json& summary, const char* key, const char* format) {
  const auto e = summary.find("engine");
  if (e == summary.end() || !e->is_object() || !e->contains(key)) return "—";
  const ordered_json& v = (*e)[key];
  if (v.is_number()) return fmt::format(fmt::runtime(format), v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

std::vector<std::string> RequiredSimColumns(const RobotInfo& robot) {
  std::vector<std::string> c = {"t_s",     "zmp_plan_x_m", "zmp_plan_y_m", "cop_valid", "cop_x_m",
                                "cop_y_m", "contact_L",    "contact_R",    "trunk_tilt_rad"};
  for (int j = 0; j < 2; ++j) {
    for (int a = 0; a < 2; ++a) c.push_back(fmt::format("foot_tilt_{}_{}_rad", kLeg[j], kAxis[a]));
    for (int a = 0; a < 3; ++a) c.push_back(fmt::format("sole_{}_{}_m", kLeg[j], kAxis[a]));
  }
  for (const std::string& n : robot.joint_names) c.push_back(n + "_torque_Nm");
  return c;
}

void CheckSimulation(const SimulationRun& sim, const RobotInfo& robot) {
  RequireColumns(sim.table, RequiredSimColumns(robot), "the columns of bipedgen simulate's sim.csv for this robot",
                 "run bipedgen simulate --from <the run's folder> again");
  for (const char* flag : {"cop_valid", "contact_L", "contact_R"}) CheckFlags(sim.table, flag);

  const JsonReader r(sim.summary_source);
  const ordered_json& s = sim.summary;
  if (!s.is_object()) NotSimulate(sim.summary_source, "a JSON object", s.dump().substr(0, 80));
  const std::string verdict = r.Get(s, "", "verdict", Type::kString).get<std::string>();
  if (verdict != "stands" && verdict != "falls") NotSimulate(r.Where("verdict"), "\"stands\" or \"falls\"", verdict);
  const ordered_json& fall = r.Get(s, "", "fall", Type::kObject, true);
  if (verdict == "stands" && !fall.is_null()) NotSimulate(r.Where("fall"), "null for a walk that stands", fall.dump());
  if (verdict == "falls") {
    if (fall.is_null()) NotSimulate(r.Where("fall"), "the fall of a walk that falls", "null");
    r.Get(fall, "fall", "time_s", Type::kNumber);
    r.Get(fall, "fall", "direction", Type::kString);
    r.Get(fall, "fall", "edge", Type::kString, true);
    const ordered_json& cause = r.Get(fall, "fall", "first_cause", Type::kObject, true);
    if (!cause.is_null()) {
      for (const char* k : {"kind", "foot", "detail"}) r.Get(cause, "fall.first_cause", k, Type::kString);
      r.Get(cause, "fall.first_cause", "time_s", Type::kNumber);
    }
  }
  const ordered_json& cop = r.Get(s, "", "cop_minus_zmp_m", Type::kObject);
  for (const char* support : {"single_support", "double_support"}) {
    const std::string path = std::string("cop_minus_zmp_m.") + support;
    const ordered_json& sup = r.Get(cop, "cop_minus_zmp_m", support, Type::kObject);
    for (const char* axis : {"x", "y"}) {
      const ordered_json& a = r.Get(sup, path, axis, Type::kObject);
      for (const char* k : {"rms", "max", "samples"}) r.Get(a, path + "." + axis, k, Type::kNumber);
    }
  }
  const ordered_json& joints = r.Get(s, "", "joints", Type::kArray);
  if (joints.size() != robot.joint_names.size())
    NotSimulate(r.Where("joints"), fmt::format("the robot's {} joints", robot.joint_names.size()),
                fmt::format("{}", joints.size()));
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const std::string path = fmt::format("joints[{}]", k);
    const std::string name = r.Get(joints[k], path, "name", Type::kString).get<std::string>();
    if (name != robot.joint_names[k])
      NotSimulate(r.Where(path + ".name"), "the robot's joint " + robot.joint_names[k] + " (q order)", name);
    r.Get(joints[k], path, "max_torque_Nm", Type::kNumber);
    r.Get(joints[k], path, "saturated_share_of_steps", Type::kNumber);
    const ordered_json& effort = r.Get(joints[k], path, "effort_Nm", Type::kNumber, true);
    if (effort.is_number() && !(effort.get<double>() > 0))
      NotSimulate(r.Where(path + ".effort_Nm"), "a positive effort limit or null", effort.dump());
  }
  const ordered_json& saturated = r.Get(s, "", "saturated_joints", Type::kArray);
  for (std::size_t k = 0; k < saturated.size(); ++k)
    if (!saturated[k].is_string())
      NotSimulate(r.Where(fmt::format("saturated_joints[{}]", k)), "a joint name", saturated[k].dump());
  const ordered_json& drift = r.Get(s, "", "drift_m", Type::kObject);
  for (const char* k : {"max_xy", "end_xy", "max_z"}) r.Get(drift, "drift_m", k, Type::kNumber);
  r.Get(s, "", "max_loaded_sole_tilt_deg", Type::kNumber);
  const ordered_json& events = r.Get(s, "", "events", Type::kArray);
  for (std::size_t k = 0; k < events.size(); ++k) r.Get(events[k], fmt::format("events[{}]", k), "kind", Type::kString);
  r.Get(s, "", "events_total", Type::kNumber);
  const ordered_json& plan = r.Get(s, "", "plan", Type::kObject);
  r.Get(plan, "plan", "duration_s", Type::kNumber);
  r.Get(plan, "plan", "samples", Type::kNumber);
  const ordered_json& simulated = r.Get(plan, "plan", "simulated_samples", Type::kNumber);
  if (simulated.get<double>() != static_cast<double>(sim.table.rows()))
    NotSimulate(r.Where("plan.simulated_samples"), fmt::format("{}, the rows of {}", sim.table.rows(), sim.table.source),
                simulated.dump());
}

std::string SimulationMismatch(const SimulationRun& sim, const ColumnTable& run, const ordered_json& summary) {
  const std::size_t n = sim.table.rows();
  if (n > run.rows()) return fmt::format("sim.csv has {} rows, analysis.csv {}", n, run.rows());
  const std::string zmp = ZmpForm(summary) == "eq6" ? "O_ZMP6" : "O_ZMP5";
  const std::pair<std::string, std::string> same[] = {
      {"t_s", "t_s"}, {"zmp_plan_x_m", zmp + "_x_m"}, {"zmp_plan_y_m", zmp + "_y_m"}};
  for (const auto& [sim_column, run_column] : same) {
    const std::vector<double>& a = sim.table.At(sim_column);
    const std::vector<double>& b = run.At(run_column);
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(a[i] - b[i]) > 1e-9 * std::max(1.0, std::abs(b[i])))
        return fmt::format("row {}: {} is {} in sim.csv, {} {} in analysis.csv", i + 1, sim_column, a[i], run_column,
                           b[i]);
  }
  return {};
}

ordered_json SimulationCard(const SimulationRun& sim) {
  const ordered_json& s = sim.summary;
  const double duration = s["plan"]["duration_s"].get<double>();
  const bool falls = s["verdict"] == "falls";
  ordered_json rows = ordered_json::array();
  const auto row = [&](const std::string& k, const std::string& v) { rows.push_back({k, v}); };
  std::string headline = fmt::format("Stands: the walk keeps its balance for its {:.2f} s in MuJoCo", duration);
  if (falls) {
    const ordered_json& f = s["fall"];
    headline = fmt::format("Falls {} at t = {:.3f} s of {:.2f} s", f["direction"].get<std::string>(),
                           f["time_s"].get<double>(), duration);
    if (f["edge"].is_string()) headline += ", over the " + f["edge"].get<std::string>();
    const ordered_json& c = f["first_cause"];
    row("first cause", c.is_null() ? std::string("none recorded")
                                   : fmt::format("{} of the {} foot at t = {:.3f} s: {}", c["kind"].get<std::string>(),
                                                 c["foot"].get<std::string>(), c["time_s"].get<double>(),
                                                 c["detail"].get<std::string>()));
  }
  const std::vector<double>& t = sim.table.At("t_s");
  row("simulated", fmt::format("{} of {:.0f} plan samples, t = {:.3f} … {:.3f} s", sim.table.rows(),
                               s["plan"]["samples"].get<double>(), t.front(), t.back()));
  row("CoP − planned ZMP, single support", CopRow(s["cop_minus_zmp_m"]["single_support"]));
  row("CoP − planned ZMP, double support", CopRow(s["cop_minus_zmp_m"]["double_support"]));
  std::string saturated;
  std::string largest = "—";
  double share = -1;
  for (const ordered_json& j : s["joints"]) {
    const std::string name = j["name"].get<std::string>();
    if (j["saturated_share_of_steps"].get<double>() > 0)
      saturated += fmt::format("{}{} ({:.1f} % of the steps)", saturated.empty() ? "" : ", ", name,
                               100 * j["saturated_share_of_steps"].get<double>());
    if (!j["effort_Nm"].is_number()) continue;
    const double effort = j["effort_Nm"].get<double>(), torque = j["max_torque_Nm"].get<double>();
    if (torque / effort > share) {
      share = torque / effort;
      largest = fmt::format("{}: {:.3g} N m, {:.0f} % of its {:.3g} N m effort limit", name, torque, 100 * share, effort);
    }
  }
  row("saturated joints (torque at the effort limit)", saturated.empty() ? std::string("none") : saturated);
  row("largest torque", largest);
  const ordered_json& d = s["drift_m"];
  row("trunk drift from the plan", fmt::format("xy max {}, at the end {}; z max {}", Mm(d["max_xy"].get<double>()),
                                               Mm(d["end_xy"].get<double>()), Mm(d["max_z"].get<double>())));
  row("largest tilt of a loaded sole", fmt::format("{:.2f}°", s["max_loaded_sole_tilt_deg"].get<double>()));
  std::map<std::string, int> kinds;
  for (const ordered_json& e : s["events"]) ++kinds[e["kind"].get<std::string>()];
  const double total = s["events_total"].get<double>();
  std::string listed;
  for (const auto& [kind, count] : kinds) listed += fmt::format("{}{} {}", listed.empty() ? "" : ", ", count, kind);
  std::string events = fmt::format("{:.0f}", total);
  // sim.json lists the first events only: then the kinds are of those.
  if (!listed.empty()) events += (total > static_cast<double>(s["events"].size()) ? ", of them listed: " : ": ") + listed;
  row("events (tipping, slipping, early strike)", events);
  row("engine", fmt::format("MuJoCo {}, time step {} s, friction {}", EngineDetail(s, "mujoco", "{}"),
                            EngineDetail(s, "timestep_s", "{:.2g}"), EngineDetail(s, "friction", "{:g}")));
  return {{"group", kSimGroup},
          {"title", "MuJoCo verdict (sim.json)"},
          {"verdict", s["verdict"]},
          {"headline", headline},
          {"rows", rows}};
}

}  // namespace bipedgen::app::report
