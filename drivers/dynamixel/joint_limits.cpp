#include "drivers/dynamixel/joint_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace skygraph::dynamixel {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// The AX-12's own range, 300 degrees about the centre.
constexpr double kServoHalfRange = 150.0 * kDeg;

std::string degrees(double rad) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", rad / kDeg);
  return b;
}
}  // namespace

JointLimits::JointLimits(std::vector<JointLimit> limits) : limits_(std::move(limits)) {
  for (std::size_t i = 0; i < limits_.size(); ++i) {
    const auto& l = limits_[i];
    if (!(l.min_rad <= l.max_rad))
      throw std::invalid_argument("joint " + l.name + " (servo " + std::to_string(l.id) +
                                  "): its minimum angle is above its maximum");
    for (std::size_t j = 0; j < i; ++j)
      if (limits_[j].id == l.id)
        throw std::invalid_argument("servo " + std::to_string(l.id) + " has two joint limits (" +
                                    limits_[j].name + " and " + l.name + ")");
  }
}

const JointLimit* JointLimits::find(std::uint8_t id) const {
  for (const auto& l : limits_)
    if (l.id == id) return &l;
  return nullptr;
}

double JointLimits::clamp(std::uint8_t id, double angle, std::string& warning) const {
  warning.clear();
  const JointLimit* l = find(id);
  const double lo = l ? std::max(l->min_rad, -kServoHalfRange) : -kServoHalfRange;
  const double hi = l ? std::min(l->max_rad, kServoHalfRange) : kServoHalfRange;
  const std::string who = l ? "joint " + l->name + " (servo " + std::to_string(id) + ")"
                            : "servo " + std::to_string(id);
  if (std::isnan(angle)) {
    warning = who + ": target is not a number; held at " + degrees((lo + hi) / 2) + " deg";
    return (lo + hi) / 2;
  }
  if (angle >= lo && angle <= hi) return angle;
  const double c = std::clamp(angle, lo, hi);
  // A target on its limit, computed with rounding (a BF centre at the limit, through the DoF
  // coupling), is held there without a warning: nothing was asked beyond the limit.
  constexpr double kRoundOff = 1e-9;  // rad
  if (std::abs(angle - c) <= kRoundOff) return c;
  warning = who + ": target " + degrees(angle) + " deg clamped to " + degrees(c) + " deg (limits " +
            degrees(lo) + " .. " + degrees(hi) + ")";
  return c;
}

JointLimits kingSpiderLimits() {
  static const double kMax[18] = {-20, 45, 90, 90, 90, 80, 45, 45, 90,
                                  90,  90, 80, 45, 0,  90, 90, 90, 80};
  static const double kMin[18] = {-45, 20,  -90, -90, -80, -90, -45, -45, -90,
                                  -90, -80, -90, 0,   -45, -90, -90, -80, -90};
  std::vector<JointLimit> v;
  for (int i = 0; i < 18; ++i)
    v.push_back({static_cast<std::uint8_t>(i + 1), "q" + std::to_string(i + 1), kMin[i] * kDeg,
                 kMax[i] * kDeg});
  return JointLimits(std::move(v));
}

}  // namespace skygraph::dynamixel
