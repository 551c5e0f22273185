// The bipedgen subcommands. Each takes its parsed options and returns an exit
// code; InputError propagates to main, which reports it (exit 2).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <bipedgen/app/exit_codes.h>
#include <bipedgen/derive/biped/paper.h>

namespace bipedgen::app {

// Options shared by every subcommand.
struct CommonOptions {
  std::string robot;   // URDF; its role map beside it unless roles is set
  std::string roles;
  std::string gait;    // .mot/.sto/.csv/.bvh
  std::string csv_angle_unit = "deg";
  std::string knee_sign = "auto";  // or "negative" (Gait2392), "positive" (Rajagopal)
  std::string bvh_map;  // a .bvh gait's role map (runtime/bvh_map.h); empty: the common names
  std::string inertia = "point";  // the leg segments: "point" masses or "rigid" bodies (model/rigid_inertia.h)
  std::string out;     // output folder
  bool quiet = false;
};

// The shipped defaults: the paper's robot and the OpenSim recording.
std::string DefaultRobotPath();
std::string DefaultGaitPath();

struct DeriveOptions {
  bool check = false;         // compare with the folder instead of writing it
  bool bench_kernels = false;  // emit the benchmark's Core and Full kernels instead of the product's
  std::string compare_paper;  // if set: write the paper comparison (docs/derivation.md) here
  std::string scalar = "double";  // the kernels' scalar type: "double" or "float" (checked by RunDerive)
  // Samples of a walk for the comparison's (5)-(6) distance; bipedgen sets it
  // from the runtime, bipedgen-derive (built without the runtime) does not.
  std::function<biped::WalkSamples(const CommonOptions&)> walk;
};

// The pipeline's own options, shared by analyze and optimize.
struct PipelineOptions {
  std::string time_scale = "drive-limit";  // or "fixed"
  double seconds_per_sample = 0.08;        // for "fixed"
  std::string zmp = "eq5";                 // or "eq6"
  int oversample = 1;
  std::string floor = "recorded";          // or "flat" (runtime/flat_floor.h)
  double offset_room = 0.0;                // [m] flat floor: the legs reach with the body this far along x
  std::string stride_scale = "auto";       // or a scale in [0.1, 1] (runtime::PlanOptions::stride_scale)
  std::string smoothing = "auto";          // or a residual target in [0, 5] deg (runtime::TimeScaleOptions)
};

struct AnalyzeOptions {
  std::vector<double> amplitude{0.0};  // sway amplitude(s) [rad]: one, or one per double-support window
  double phase = 0.0;                   // sway phase offset [rad]
};

// bipedgen report (docs/report.md): from a run's folder, or from an analysis
// with the given sway (and the unbalanced case, amplitude 0).
struct ReportOptions {
  std::string from;                    // a run's output folder; empty: analyse here
  std::vector<double> amplitude{0.0};  // without --from: as analyze's
  double phase = 0.0;
  bool no_3d = false;                  // leave three.js and the 3D view out
  std::string js_dir;                  // the Debian javascript folder; empty: /usr/share/javascript
};

// bipedgen optimize (docs/optimize.md): the sway that keeps the ZMP in the foot.
struct OptimizeOptions {
  std::string solver = "ipopt";             // or "nlopt"
  std::string algorithm;                    // nlopt: slsqp (default), mma or cobyla
  std::string hessian;                      // ipopt: quasi-newton (default) or finite-difference
  std::string objective = "max-margin";     // or "min-amplitude"
  double margin = 0.005;                    // [m] the margin min-amplitude requires
  bool per_step = false;                    // one amplitude per double-support window
  std::string polygon = "lateral";          // or "full" (the 2-D support polygon)
  double phase_start = 1.5707963267948966;  // [rad] pi/2, the half-step phase
  double amplitude_start = 0.1;             // [rad]
  int max_iterations = 1000;                // Ipopt iterations; NLopt evaluations
  std::string balance = "lateral";          // or "2d": also the body's forward offset (needs --floor flat)
  double offset_spacing = 0.3;              // [s] the offset's knots at most this far apart (2d)
  double offset_room = 0.05;                // [m] the offset's bound; the legs lowered to reach within it (2d)
  // The comparison solves besides the optimum: "auto" (lateral: both, 2d:
  // paper-phase), "all" (the paper's phase fixed, and the same problem
  // started at phase 0), "paper-phase", or "none".
  std::string compare = "auto";
};

// bipedgen simulate (docs/simulate.md): the planned walk in MuJoCo.
struct SimulateOptions {
  std::string from = "out";            // a run's output folder
  std::vector<double> amplitude;       // instead of --from: analyse here with this sway
  double phase = 0.0;
  std::string export_mjcf;             // write the MJCF model with keyframes here, and do not simulate
  double timestep = 1e-4;              // [s]
  double friction = 1.0;
  double contact_time_constant = 0.001;  // [s], MuJoCo's solref for the soles on the floor
  double fall_tilt_deg = 30.0;
  // The feet's give under load (simulate/foot_admittance.h); with the CoP feedback, all 0: a pure replay.
  double foot_spring_gain = 1.0;
  double foot_compliance = 3e-4;  // [m/N]
  // The double support's CoP feedback through the trunk (simulate/foot_admittance.h); 0: off.
  double cop_shift_rate = 4.0;  // [1/s]
  double cop_shift_leak = 0.3;  // [s]
  double cop_highpass = 0.3;    // [s]
};

ExitCode RunAnalyze(const CommonOptions& common, const PipelineOptions& pipeline, const AnalyzeOptions& options);
ExitCode RunOptimize(const CommonOptions& common, const PipelineOptions& pipeline, const OptimizeOptions& options);
ExitCode RunReport(const CommonOptions& common, const PipelineOptions& pipeline, const ReportOptions& options);
ExitCode RunDerive(const CommonOptions& common, const DeriveOptions& options);
ExitCode RunSimulate(const CommonOptions& common, const PipelineOptions& pipeline, const SimulateOptions& options);

}  // namespace bipedgen::app
