// The CSV gait reader on arbitrary bytes (runtime/gait_io.h), with the angles
// read as degrees and as radians: the unit changes which angles are in range.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/gait_check.h"
#include <bipedgen/runtime/gait_io.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bipedgen;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.csv";
  for (const runtime::AngleUnit unit : {runtime::AngleUnit::kDegrees, runtime::AngleUnit::kRadians}) {
    runtime::GaitReadOptions options;
    options.csv_angle_unit = unit;
    fuzz::ExpectValueOrInputError(
        [&] {
          fuzz::CheckRecording(runtime::ParseGait(text, source, options), options, source, "csv");
        },
        {source});
  }
  return 0;
}
