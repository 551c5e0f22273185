// How the commands' errors become exit codes and messages (app/cli.h): an
// InputError is bad input (2) with its message, any other exception an
// internal error (1) that asks to be reported, and a command's own code passes.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include <bipedgen/app/cli.h>
#include <bipedgen/model/input_error.h>

namespace bipedgen::app {
namespace {

struct Reported {
  int code = -1;
  std::string stderr_text;
};

Reported RunCommand(const std::function<ExitCode()>& command) {
  testing::internal::CaptureStderr();
  Reported r;
  r.code = RunReportingErrors("bipedgen", command);
  r.stderr_text = testing::internal::GetCapturedStderr();
  return r;
}

TEST(ReportingErrors, InputErrorExitsTwoWithItsWholeMessage) {
  const Reported r = RunCommand([]() -> ExitCode {
    throw InputError({.what = "bad", .where = "here", .expected = "good", .got = "bad", .hint = "fix it"});
  });
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.stderr_text, "bipedgen: error: here: bad: expected good, got bad (hint: fix it)\n");
}

TEST(ReportingErrors, AnyOtherExceptionIsAnInternalErrorExitingOne) {
  const Reported r = RunCommand([]() -> ExitCode { throw std::out_of_range("map::at"); });
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.stderr_text,
            "bipedgen: error: internal error: map::at (please report this with the command line)\n");
}

TEST(ReportingErrors, ACommandsOwnCodePassesSilently) {
  for (const ExitCode c : {ExitCode::kOk, ExitCode::kInfeasible, ExitCode::kStale, ExitCode::kNotConverged}) {
    const Reported r = RunCommand([c] { return c; });
    EXPECT_EQ(r.code, ToInt(c));
    EXPECT_EQ(r.stderr_text, "");
  }
}

}  // namespace
}  // namespace bipedgen::app
