// Recordings made from others as text, for the tests: the same walk written in
// another model's convention, or with more noise.
#pragma once

#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace bipedgen::test_support {

// An OpenSim file's text with f applied to every value of the columns whose
// name `pick` accepts, written with 17 digits; the other fields as they were.
template <class Pick, class F>
std::string TransformColumns(const std::string& mot, Pick pick, F f) {
  std::istringstream in(mot);
  std::string line, out;
  bool header_done = false, names_read = false;
  std::vector<std::size_t> picked;
  while (std::getline(in, line)) {
    if (names_read) {
      std::vector<std::string> fields;
      std::istringstream ls(line);
      for (std::string v; ls >> v;) fields.push_back(v);
      for (const std::size_t k : picked)
        if (k < fields.size()) {
          char digits[32];
          std::snprintf(digits, sizeof digits, "%.17g", f(std::stod(fields[k])));
          fields[k] = digits;
        }
      line.clear();
      for (std::size_t k = 0; k < fields.size(); ++k) line += (k ? "\t" : "") + fields[k];
    } else if (header_done) {
      std::istringstream ls(line);
      std::size_t k = 0;
      for (std::string v; ls >> v; ++k)
        if (pick(v)) picked.push_back(k);
      names_read = true;
    }
    if (line == "endheader") header_done = true;
    out += line + "\n";
  }
  return out;
}

// Every column whose name starts with `prefix` negated, every digit kept (the
// default recording's knees in Rajagopal's convention, for prefix "knee_angle_").
inline std::string NegateColumns(const std::string& mot, const std::string& prefix) {
  return TransformColumns(
      mot, [&](const std::string& name) { return name.rfind(prefix, 0) == 0; }, [](double v) { return -v; });
}

// Seeded white noise of standard deviation `sigma` (the file's unit) added to
// the hip flexion and knee columns, as a noisier motion capture would give.
inline std::string WithWhiteNoise(const std::string& mot, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  return TransformColumns(
      mot, [](const std::string& name) { return name.rfind("hip_flexion_", 0) == 0 || name.rfind("knee_angle_", 0) == 0; },
      [&](double v) { return v + noise(rng); });
}

}  // namespace bipedgen::test_support
