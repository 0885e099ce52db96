// Angles: pi and conversions between degrees and radians (the library works in radians; degrees
// appear only in reports, command lines and the Cornell metric's 30-degree limit).
#pragma once

namespace vqgrasp {

inline constexpr double kPi = 3.14159265358979323846;

constexpr double deg_to_rad(double degrees) {
  return degrees * (kPi / 180.0);
}
constexpr double rad_to_deg(double radians) {
  return radians * (180.0 / kPi);
}

}  // namespace vqgrasp
