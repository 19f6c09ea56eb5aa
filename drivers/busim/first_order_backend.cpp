#include "drivers/busim/first_order_backend.h"

#include <algorithm>
#include <cmath>

namespace skygraph::busim {

FirstOrderBackend::FirstOrderBackend(const std::vector<int>& ids, IrDistances ir) : ir_(ir) {
  for (int id : ids) servos_[id] = Servo{};
}

void FirstOrderBackend::setTorque(int id, bool on) {
  if (auto it = servos_.find(id); it != servos_.end()) it->second.torque = on;
}

void FirstOrderBackend::setGoal(int id, double angle, double speed) {
  if (auto it = servos_.find(id); it != servos_.end()) {
    it->second.goal = angle;
    it->second.max_speed = speed;
  }
}

ServoReading FirstOrderBackend::reading(int id) const {
  ServoReading r;
  if (auto it = servos_.find(id); it != servos_.end()) {
    r.angle = it->second.angle;
    r.speed = it->second.speed;
  }
  return r;
}

void FirstOrderBackend::advance(double dt) {
  if (!(dt > 0)) return;
  for (auto& [id, s] : servos_) {
    const double before = s.angle;
    if (s.torque) {
      const double step = s.max_speed * dt;
      s.angle += std::clamp(s.goal - s.angle, -step, step);
    }
    s.speed = (s.angle - before) / dt;
  }
}

}  // namespace skygraph::busim
