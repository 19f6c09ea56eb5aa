// Servos that move straight toward their goal at their moving speed while their torque is on,
// and hold still when it is off; the IR distances are fixed.
#pragma once

#include <map>
#include <vector>

#include "drivers/busim/servo_backend.h"

namespace skygraph::busim {

class FirstOrderBackend : public ServoBackend {
 public:
  explicit FirstOrderBackend(const std::vector<int>& ids, IrDistances ir = {});

  void setTorque(int id, bool on) override;
  void setGoal(int id, double angle, double speed) override;
  ServoReading reading(int id) const override;
  IrDistances irDistances() const override { return ir_; }
  void advance(double dt) override;

 private:
  struct Servo {
    double angle = 0;
    double goal = 0;
    double max_speed = 0;
    double speed = 0;
    bool torque = false;
  };
  std::map<int, Servo> servos_;
  IrDistances ir_;
};

}  // namespace skygraph::busim
