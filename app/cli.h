// Command-line pieces shared by bipedgen and bipedgen-derive: the common
// options, the shipped defaults, and the mapping of errors to exit codes.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include <bipedgen/app/commands.h>

namespace bipedgen::app {

// Option values, checked as text before CLI11 converts them (its conversion
// reads "" as 0, "010" as octal 8, and takes nan, inf and hexadecimal); each
// refusal is a usage error (exit 2) naming the option, numbers shown with six
// digits, offending text escaped (docs/errors.md, "Options").
// A decimal number (sign, digits, point, exponent), finite.
CLI::Validator FiniteReal();
// The plausible robot time per recorded sample [s] (--seconds-per-sample):
// 0.001 s runs the 60 Hz recording 17 times faster than the person walked,
// beyond any drive (1e-12 s gave forces of 5.6e20 N); 60 s makes a step last
// an hour (docs/errors.md).
constexpr double kMinSecondsPerSample = 1e-3;
constexpr double kMaxSecondsPerSample = 60.0;
// The largest RMS residual --smoothing takes [deg].
constexpr double kMaxSmoothingDeg = 5.0;
// ... and > 0, >= 0, or within [lo, hi] (unit for the message).
CLI::Validator PositiveReal();
CLI::Validator NonNegativeReal();
CLI::Validator RealIn(double lo, double hi, const std::string& unit = "");
// What is wrong with `text` as "auto" or a decimal number in [lo, hi] ("" when
// nothing), `noun` naming the number: the check of AutoOrIn (cli.cc), for
// values read from files.
std::string AutoOrInProblem(const std::string& text, double lo, double hi, const std::string& noun,
                            const std::string& unit = "");
// A sway phase [rad]: within one turn either way, +-2 pi. A phase is an angle
// (the sway repeats with 2 pi), and far beyond a turn cos() loses its digits
// (1e308 gives a constant th2); refused, not reduced, so the outputs record
// the phase as given.
CLI::Validator PhaseValue();
// Decimal digits only (leading zeros dropped: 010 is ten), within [lo, hi].
// It rewrites the value, so it is given with ->transform(), not ->check()
// (CLI11 hands check() validators a copy).
CLI::Validator IntegerIn(long lo, long hi);
// A path: not empty, UTF-8 (the outputs record it in JSON, which holds only UTF-8).
CLI::Validator PathValue();

void AddCommonOptions(CLI::App& cmd, CommonOptions& o, const std::string& default_out);
void AddPipelineOptions(CLI::App& cmd, PipelineOptions& o);
void AddDeriveOptions(CLI::App& cmd, DeriveOptions& o);

// Runs a command: InputError -> exit 2 with its message, any other exception
// -> exit 1 (internal error); prints "<program>: error: ..." to stderr.
int RunReportingErrors(const std::string& program, const std::function<ExitCode()>& command);

}  // namespace bipedgen::app
