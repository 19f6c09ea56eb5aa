// What the bus simulator's servos and IR sensor are made of: the simulator speaks the protocol
// and keeps the control tables, a backend says where the joints are. The first-order backend
// (first_order_backend.h) is for the driver's tests; the ODE King Spider is spider_backend.h.
#pragma once

namespace skygraph::busim {

// Physical units: rad (0 at the horn's centre), rad/s, load as a fraction of the maximum torque
// (-1..1, negative clockwise), volts, degrees Celsius.
struct ServoReading {
  double angle = 0;
  double speed = 0;
  double load = 0;
  double voltage = 12.0;
  double temperature = 35.0;
};

// Metres from the AX-S1's three IR sensors to the nearest obstacle.
struct IrDistances {
  double left = 0.3;
  double center = 0.3;
  double right = 0.3;
  // The AX-S1's obstacle-detected flag: what the simulator reports when the robot touches the
  // wall (a real AX-S1 sets it when a reading passes its threshold).
  bool obstacle = false;
};

class ServoBackend {
 public:
  virtual ~ServoBackend() = default;
  virtual void setTorque(int id, bool on) = 0;
  // Move toward `angle` at most at `speed` (rad/s) while the torque is on.
  virtual void setGoal(int id, double angle, double speed) = 0;
  virtual ServoReading reading(int id) const = 0;
  virtual IrDistances irDistances() const = 0;
  // Called before each request is answered with the wall-clock time since the last call.
  virtual void advance(double dt) = 0;
  // A SYNC_WRITE of goals was obeyed: a lockstep backend lets one control cycle pass here.
  virtual void goalsSynced() {}
  // A broadcast torque-on, which the Bioloid node sends before each episode with the start pose
  // as goals: a simulated robot stands in for the operator who puts the robot back at its start.
  virtual void placeAtStart() {}
};

}  // namespace skygraph::busim
