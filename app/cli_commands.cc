#include <bipedgen/app/cli_commands.h>

#include <bipedgen/app/cli.h>

namespace bipedgen::app {

void AddAnalyzeOptions(CLI::App& cmd, AnalyzeOptions& o) {
  cmd.add_option("--amplitude", o.amplitude,
                      "sway amplitude th2 [rad]: one, or one per double-support window")
      ->check(FiniteReal())
      ->capture_default_str();
  cmd.add_option("--phase", o.phase,
                      "sway phase offset [rad]: 0 puts the largest inclination in mid double support (the "
                      "paper's choice), pi/2 = 1.5708 in mid single support; within +-2 pi")
      ->check(PhaseValue())
      ->capture_default_str();
}

void AddOptimizeOptions(CLI::App& cmd, OptimizeOptions& o) {
  cmd.add_option("--solver", o.solver, "ipopt or nlopt")
      ->check(CLI::IsMember({"ipopt", "nlopt"}))
      ->capture_default_str();
  cmd.add_option("--algorithm", o.algorithm,
                       "with --solver nlopt: slsqp (default) or mma (gradient-based), cobyla (derivative-free)")
      ->check(CLI::IsMember({"slsqp", "mma", "cobyla"}));
  cmd.add_option("--hessian", o.hessian,
                       "with --solver ipopt: quasi-newton (default, L-BFGS) or finite-difference (central differences "
                       "of the exact gradient); no exact Hessian exists")
      ->check(CLI::IsMember({"quasi-newton", "finite-difference", "exact"}));
  cmd.add_option("--objective", o.objective,
                       "max-margin: the largest smallest margin; min-amplitude: the smallest sway with --margin")
      ->check(CLI::IsMember({"max-margin", "min-amplitude"}))
      ->capture_default_str();
  cmd.add_option("--margin", o.margin, "the margin min-amplitude requires [m]")
      ->check(NonNegativeReal())
      ->capture_default_str();
  cmd.add_flag("--per-step", o.per_step, "one amplitude per double-support window");
  cmd.add_option("--polygon", o.polygon,
                       "lateral: the ZMP within the support polygon's lateral extent (the paper's criterion); full: "
                       "inside every edge of the 2-D polygon")
      ->check(CLI::IsMember({"lateral", "full"}))
      ->capture_default_str();
  cmd.add_option("--phase-start", o.phase_start,
                       "initial sway phase [rad], in [-pi, pi]: pi/2 the half-step phase; the paper's 0 is also run "
                       "and reported")
      ->check(FiniteReal())
      ->capture_default_str();
  cmd.add_option("--amplitude-start", o.amplitude_start,
                       "initial sway amplitude [rad], at most the largest the roll joints' limits allow")
      ->check(NonNegativeReal())
      ->capture_default_str();
  cmd.add_option("--max-iterations", o.max_iterations,
                       "Ipopt's iteration limit, NLopt's evaluation limit")
      ->transform(IntegerIn(1, 100000000))
      ->capture_default_str();
  cmd.add_option("--balance", o.balance,
                       "lateral: the th2 = -th6 sway alone (the paper's problem); 2d: also the body's forward offset "
                       "over the feet, by the legs' IK, against the full polygon (needs --floor flat)")
      ->check(CLI::IsMember({"lateral", "2d"}))
      ->capture_default_str();
  cmd.add_option("--offset-spacing", o.offset_spacing,
                       "with --balance 2d: the body offset's knots at most this far apart [s]")
      ->check(PositiveReal())
      ->capture_default_str();
  cmd.add_option("--offset-room", o.offset_room,
                       "with --balance 2d: how far the body may move along x [m]; the legs are lowered to reach "
                       "anywhere within it")
      ->check(RealIn(1e-4, 0.2, "m"))
      ->capture_default_str();
  cmd.add_option("--compare", o.compare,
                       "the comparison solves besides the optimum: all (the paper's phase 0 fixed, and a local solve "
                       "started at phase 0), paper-phase, none; auto: all with --balance lateral, paper-phase with 2d")
      ->check(CLI::IsMember({"auto", "all", "paper-phase", "none"}))
      ->capture_default_str();
}

void AddSimulateOptions(CLI::App& cmd, SimulateOptions& o) {
  CLI::Option* simulate_from =
      cmd.add_option("--from", o.from,
                           "a run's output folder (inputs.json, analysis.json): its robot, gait and sway; the results "
                           "go there unless --out says otherwise")
          ->check(PathValue())
          ->capture_default_str();
  cmd.add_option("--amplitude", o.amplitude,
                       "instead of --from: analyse here with this sway amplitude [rad], one or one per double-support "
                       "window")
      ->check(FiniteReal())
      ->excludes(simulate_from);
  cmd.add_option("--phase", o.phase, "with --amplitude: the sway phase [rad], within +-2 pi")
      ->check(PhaseValue())
      ->capture_default_str()
      ->excludes(simulate_from);
  cmd.add_option("--export-mjcf", o.export_mjcf,
                       "write the MuJoCo model (MJCF) with a keyframe per plan sample to this file instead of "
                       "simulating, for MuJoCo's own viewer")
      ->check(PathValue());
  cmd.add_option("--timestep", o.timestep, "simulation time step [s], at most 5e-4")
      ->check(PositiveReal())
      ->capture_default_str();
  cmd.add_option("--friction", o.friction, "friction coefficient of the soles on the floor")
      ->check(PositiveReal())
      ->capture_default_str();
  cmd.add_option("--contact-time-constant", o.contact_time_constant,
                 "the soles' contact with the floor settles with this time constant (MuJoCo's solref) [s], at least "
                 "twice the time step: smaller is a harder floor")
      ->check(RealIn(1e-5, 1.0, "s"))
      ->capture_default_str();
  cmd.add_option("--foot-spring-gain", o.foot_spring_gain,
                 "the replayed controller raises a landing foot by this share of how much further its spring is "
                 "compressed than planned (0: off)")
      ->check(RealIn(0.0, 10.0))
      ->capture_default_str();
  cmd.add_option("--foot-compliance", o.foot_compliance,
                 "and by this much per newton of its vertical load above the plan's [m/N] (0: off)")
      ->check(RealIn(0.0, 0.01, "m/N"))
      ->capture_default_str();
  cmd.add_option("--cop-shift-rate", o.cop_shift_rate,
                 "in double support the trunk moves over the feet at this rate times the measured CoP's error from "
                 "the plan's ZMP, which moves the CoP back through the trunk's acceleration [1/s] (0: off; with "
                 "--foot-spring-gain 0 --foot-compliance 0 the servos replay the joint trajectories alone)")
      ->check(RealIn(0.0, 100.0, "1/s"))
      ->capture_default_str();
  cmd.add_option("--cop-shift-leak", o.cop_shift_leak,
                 "the trunk returns to its planned place over the feet with this time constant [s]")
      ->check(RealIn(0.01, 10.0, "s"))
      ->capture_default_str();
  cmd.add_option("--cop-highpass", o.cop_highpass,
                 "the CoP's error is fed back less its mean over about this long, so that a lasting error does not "
                 "move the trunk away [s] (0: all of it)")
      ->check(RealIn(0.0, 100.0, "s"))
      ->capture_default_str();
  cmd.add_option("--fall-tilt", o.fall_tilt_deg,
                       "the trunk tilted this far from upright has fallen [deg]")
      ->check(RealIn(1.0, 89.0, "deg"))
      ->capture_default_str();
}

}  // namespace bipedgen::app
