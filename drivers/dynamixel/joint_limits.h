// Safety limits on what the driver sends: each servo's goal angle kept inside its joint's
// range (a warning naming the joint when a target was outside), and a maximum moving speed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skygraph::dynamixel {

struct JointLimit {
  std::uint8_t id = 0;  // the servo that drives the joint
  std::string name;     // the joint's name in warnings ("q3")
  double min_rad = 0;
  double max_rad = 0;
};

class JointLimits {
 public:
  JointLimits() = default;
  // Throws std::invalid_argument on a repeated id or min > max.
  explicit JointLimits(std::vector<JointLimit> limits);

  // `angle` kept in its joint's range; `warning` says what was clamped (empty when nothing).
  // A servo with no limit listed only has the AX-12's own +-150 degrees; NaN goes to the
  // middle of the range.
  double clamp(std::uint8_t id, double angle, std::string& warning) const;
  const JointLimit* find(std::uint8_t id) const;
  const std::vector<JointLimit>& all() const { return limits_; }

 private:
  std::vector<JointLimit> limits_;
};

// The King Spider's 18 joints q1..q18 on servos 1..18 with SkyAI's angle limits (degrees:
// max -20 45 90 90 90 80 45 45 90 90 90 80 45 0 90 90 90 80, min -45 20 -90 -90 -80 -90 -45 -45
// -90 -90 -80 -90 0 -45 -90 -90 -80 -90), taken as servo angles, 0 at the horn's centre.
JointLimits kingSpiderLimits();

}  // namespace skygraph::dynamixel
