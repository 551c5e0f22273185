// A small, hand-made simulation of a run, as bipedgen simulate would leave it
// in the run's folder (sim.csv and sim.json), for the report's physics tests:
// fast, and with what a real run of the default walk lacks (samples without a
// loaded sole, a saturated joint, a joint without an effort limit).
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tests/report/report_test_util.h"

namespace bipedgen::report_test {

// The default robot's joints (robots/trojnacki2011.urdf), in q order.
inline const std::vector<std::string>& DefaultJointNames() {
  static const std::vector<std::string> names = {"L_hip_yaw",   "L_hip_roll", "L_hip_pitch",   "L_knee",
                                                 "L_ankle_pitch", "L_ankle_roll", "R_hip_yaw",  "R_hip_roll",
                                                 "R_hip_pitch", "R_knee",     "R_ankle_pitch", "R_ankle_roll"};
  return names;
}

struct SimFixture {
  std::vector<std::string> names;  // sim.csv's header, in bipedgen simulate's order
  Csv columns;                     // its rows, by column
  nlohmann::ordered_json summary;  // sim.json

  std::size_t rows() const { return columns.at("t_s").size(); }
  // Rows without a loaded sole: cop_valid 0 and the CoP 0, as simulate writes them.
  static bool Masked(std::size_t row) { return row > 0 && row % 5 == 0; }

  std::string CsvText() const {
    std::string s;
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (c) s += ',';
      s += names[c];
    }
    s += '\n';
    char buf[64];
    for (std::size_t r = 0; r < rows(); ++r) {
      for (std::size_t c = 0; c < names.size(); ++c) {
        std::snprintf(buf, sizeof buf, "%.17g", columns.at(names[c])[r]);
        if (c) s += ',';
        s += buf;
      }
      s += '\n';
    }
    return s;
  }
  void Write(const fs::path& dir) const {
    std::ofstream(dir / "sim.csv") << CsvText();
    std::ofstream(dir / "sim.json") << summary.dump(2) << "\n";
  }
};

// The first `rows` samples of the run in run_dir: its times and planned ZMP
// (the form analysis.json names), so the report takes it for this run's
// simulation; every other column made-up numbers, different in every row and
// column and printed to round-trip exactly. The walk falls backward after the
// last row. R_ankle_roll has no effort limit, L_knee saturates.
inline SimFixture MakeSimFixture(const fs::path& run_dir, std::size_t rows = 30) {
  const Csv run = ReadCsv(run_dir / "analysis.csv");
  const nlohmann::json analysis = nlohmann::json::parse(ReadText(run_dir / "analysis.json"));
  const std::string form = analysis["sway"]["zmp_form"].get<std::string>().rfind("eq6", 0) == 0 ? "O_ZMP6" : "O_ZMP5";
  SimFixture f;
  f.names = {"t_s",          "zmp_plan_x_m", "zmp_plan_y_m", "cop_valid",   "cop_x_m",     "cop_y_m",
             "force_L_x_N",  "force_L_y_N",  "force_L_z_N",  "force_R_x_N", "force_R_y_N", "force_R_z_N",
             "contact_L",    "contact_R",    "base_x_m",     "base_y_m",    "base_z_m",    "base_qw",
             "base_qx",      "base_qy",      "base_qz",      "trunk_tilt_rad", "foot_tilt_L_x_rad",
             "foot_tilt_L_y_rad", "foot_tilt_R_x_rad", "foot_tilt_R_y_rad", "sole_L_x_m", "sole_L_y_m",
             "sole_L_z_m",   "sole_R_x_m",   "sole_R_y_m",   "sole_R_z_m"};
  for (const std::string& n : DefaultJointNames()) f.names.push_back(n + "_error_rad");
  for (const std::string& n : DefaultJointNames()) f.names.push_back(n + "_torque_Nm");
  for (std::size_t c = 0; c < f.names.size(); ++c) {
    const std::string& n = f.names[c];
    std::vector<double>& v = f.columns[n];
    for (std::size_t r = 0; r < rows; ++r) {
      const double made_up = 0.01 * std::sin(0.37 * static_cast<double>(r) + 1.3 * static_cast<double>(c)) +
                             1e-5 * static_cast<double>(c);
      double x = made_up;
      if (n == "t_s") x = run.at("t_s")[r];
      else if (n == "zmp_plan_x_m") x = run.at(form + "_x_m")[r];
      else if (n == "zmp_plan_y_m") x = run.at(form + "_y_m")[r];
      else if (n == "cop_valid") x = SimFixture::Masked(r) ? 0 : 1;
      else if (n == "cop_x_m" || n == "cop_y_m") x = SimFixture::Masked(r) ? 0 : made_up;
      else if (n == "contact_L" || n == "contact_R") x = (r / 7 + (n == "contact_R")) % 2;
      else if (n.find("_torque_Nm") != std::string::npos) x = 150 * made_up;  // up to +-1.5 N m, the effort limit
      v.push_back(x);
    }
  }
  const double t_last = run.at("t_s")[rows - 1], dt = run.at("t_s")[1] - run.at("t_s")[0];
  const nlohmann::ordered_json tipping = {
      {"kind", "tipping"}, {"time_s", 0.0677}, {"foot", "left"}, {"detail", "tilted 2.0 deg, over the left heel"}};
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (const std::string& n : DefaultJointNames())
    joints.push_back({{"name", n},
                      {"max_torque_Nm", n == "L_knee" ? 1.5 : 0.75},
                      {"effort_Nm", n == "R_ankle_roll" ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(1.5)},
                      {"max_torque_share_of_effort", n == "R_ankle_roll" ? nlohmann::ordered_json(nullptr)
                                                                         : nlohmann::ordered_json(n == "L_knee" ? 1.0 : 0.5)},
                      {"saturated_share_of_steps", n == "L_knee" ? 0.25 : 0.0},
                      {"servo_kp_Nm_rad", 100.0},
                      {"servo_kd_Nm_s_rad", 1.0},
                      {"tracking_rms_rad", 0.001},
                      {"tracking_max_rad", 0.002}});
  const auto stats = [](double rms, double max, int samples) {
    return nlohmann::ordered_json{{"rms", rms}, {"max", max}, {"samples", samples}};
  };
  f.summary = {
      {"verdict", "falls"},
      {"fall",
       {{"time_s", t_last + 0.5 * dt},
        {"direction", "backward"},
        {"edge", "left heel"},
        {"first_cause", tipping}}},
      {"cop_minus_zmp_m",
       {{"single_support", {{"x", stats(0.0255, 0.0597, 13)}, {"y", stats(0.0151, 0.0227, 13)}}},
        {"double_support", {{"x", stats(0.0496, 0.0984, 9)}, {"y", stats(0.0347, 0.0477, 9)}}}}},
      {"joints", joints},
      {"saturated_joints", {"L_knee"}},
      {"drift_m", {{"max_xy", 0.1458}, {"end_xy", 0.1402}, {"max_z", 0.0174}}},
      {"max_loaded_sole_tilt_deg", 29.13},
      {"events", {{{"kind", "slipping"}, {"time_s", 0.03}, {"foot", "left"}, {"detail", "slid 9.0 mm while loaded"}},
                  tipping}},
      {"events_total", 2},
      {"plan", {{"samples", run.at("t_s").size()}, {"duration_s", run.at("t_s").back() - run.at("t_s").front()},
                {"simulated_samples", rows}}},
      {"engine", {{"mujoco", "2.2.2"}, {"timestep_s", 1e-4}, {"friction", 1.0}}}};
  return f;
}

}  // namespace bipedgen::report_test
