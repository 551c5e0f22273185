// Which way a recording's knee angle counts flexion. OpenSim's models differ:
// Gait2392 and Gait2354 write knee_angle negative in flexion (-120..10 deg),
// Rajagopal 2015 and the models built on it positive (0..120 deg). The file
// does not say which; the walk does: a walking knee flexes 50-75 deg one way
// and barely passes zero the other.
#pragma once

#include <span>
#include <string>

namespace bipedgen::runtime {

enum class KneeSign {
  kDetect,           // found from the data (DetectKneeSign)
  kFlexionNegative,  // Gait2392, Gait2354
  kFlexionPositive,  // Rajagopal 2015 and its descendants
};

// How the recording's knee convention was decided, for the summary and inputs.json.
struct KneeConvention {
  KneeSign file_sign = KneeSign::kFlexionNegative;  // never kDetect once decided
  std::string decided_by = "detected";  // "detected", "option" or "skeleton geometry"
};

// The detection rule's thresholds: a knee is read as flexing one way when its
// extreme that way is at least kMinFlexion and its extreme the other way at most
// kMaxCounterShare of that.
inline constexpr double kKneeMinFlexionRad = 0.5235987755982988;  // 30 deg
inline constexpr double kKneeMaxCounterShare = 0.4;

// The sign of flexion of both knees' angle series [rad], each named for messages
// (`source` is the recording's path). Throws InputError when the two knees
// disagree or neither flexes clearly one way.
KneeSign DetectKneeSign(std::span<const double> left, std::span<const double> right,
                        const std::string& source);

// "flexion negative (Gait2392)" or "flexion positive (Rajagopal)".
std::string KneeSignName(KneeSign sign);

}  // namespace bipedgen::runtime
