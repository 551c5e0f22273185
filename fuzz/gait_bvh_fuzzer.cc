// The BVH gait reader on arbitrary bytes (runtime/bvh_reader.h, through
// ParseGait). An input with a NUL byte is a role map (runtime/bvh_map.h), the
// NUL, then the BVH text; without one the roles come from the common names.
// The length limits are lowered to two samples so that short inputs reach the
// decomposition's promises too (the limits themselves are gait_io.cc's, which
// gait_mot and gait_csv fuzz with the defaults).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz/gait_check.h"
#include <bipedgen/runtime/bvh_map.h>
#include <bipedgen/runtime/gait_io.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bipedgen;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string source = "fuzz.bvh", map_source = "fuzz.map";
  const std::size_t nul = text.find('\0');
  const std::string_view map = nul == std::string_view::npos ? std::string_view() : text.substr(0, nul);
  if (nul != std::string_view::npos) text.remove_prefix(nul + 1);
  fuzz::ExpectValueOrInputError(
      [&] {
        runtime::GaitReadOptions options;
        options.min_samples = 2;
        options.min_duration_s = 0.0;
        if (nul != std::string_view::npos) {
          options.bvh_joints = runtime::ParseBvhMap(map, map_source);
          fuzz::Require(options.bvh_joints.source == map_source, "role map source not as read");
        }
        fuzz::CheckRecording(runtime::ParseGait(text, source, options), options, source, "bvh");
      },
      {source, map_source});
  return 0;
}
