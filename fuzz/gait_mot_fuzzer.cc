// The OpenSim (.mot/.sto) gait reader on arbitrary bytes (runtime/gait_io.h).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/gait_check.h"
#include <bipedgen/runtime/gait_io.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bipedgen;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.mot";  // .sto takes the same reader
  const runtime::GaitReadOptions options;
  fuzz::ExpectValueOrInputError(
      [&] {
        fuzz::CheckRecording(runtime::ParseGait(text, source, options), options, source,
                             "opensim");
      },
      {source});
  return 0;
}
