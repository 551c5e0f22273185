// The promises of runtime/gait_io.h about a recording it accepts.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "fuzz/fuzz_check.h"
#include <bipedgen/runtime/gait_io.h>

namespace bipedgen::fuzz {

inline void CheckRecording(const runtime::GaitRecording& g, const runtime::GaitReadOptions& o,
                           const std::string& source, const std::string& format) {
  Require(g.source == source && g.format == format, "source or format not as read");
  Require(g.size() >= o.min_samples && g.size() >= 2, "fewer samples than min_samples");
  const std::size_t n = g.time.size();
  for (const std::vector<double>* angles :
       {&g.hip_flexion_left, &g.hip_flexion_right, &g.knee_angle_left, &g.knee_angle_right}) {
    Require(angles->size() == n, "an angle column not as long as time");
    for (double a : *angles)
      Require(std::isfinite(a) && std::abs(a) <= std::numbers::pi, "angle beyond +-pi rad");
  }
  for (std::size_t i = 0; i < n; ++i) {
    Require(std::isfinite(g.time[i]), "time not finite");
    Require(i == 0 || g.time[i] > g.time[i - 1], "time not strictly increasing");
  }
  Require(std::isfinite(g.duration()) && g.duration() >= o.min_duration_s,
          "duration not finite or shorter than min_duration_s");
  Require(std::isfinite(g.sample_rate_hz) && g.sample_rate_hz > 0.0,
          "sample rate not finite and positive");
}

}  // namespace bipedgen::fuzz
