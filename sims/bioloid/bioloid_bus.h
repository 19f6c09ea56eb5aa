// The Bioloid node's connection "port": the King Spider through the Dynamixel servo bus
// (drivers/dynamixel), each control cycle one SYNC_WRITE of the 18 goals, the present positions
// read as the AX-12 reports them (0..1023 over 300 degrees) and the AX-S1's IR read.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace skygraph::dynamixel {
class Bus;
}

namespace skygraph::bioloid {

// A refusal at load: which parameter, and why.
class BusRefusal : public std::runtime_error {
 public:
  BusRefusal(std::string param, const std::string& message)
      : std::runtime_error(message), param_(std::move(param)) {}
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};

struct BusReading {
  Eigen::VectorXd q;      // rad, quantised to the AX-12's 0.29 degree steps
  double distance = 0;    // m, from the AX-S1's centre reading (ir_range when it reads 0)
  bool obstacle = false;  // the AX-S1's obstacle-detected flag
};

class BioloidBus {
 public:
  // Opens `port` at `baud` and pings servos 1..18 and the AX-S1: BusRefusal naming the
  // parameter when the port is missing or busy ("port"), nothing answers ("baud"), or a servo
  // or the sensor is not on the bus ("port", "sensor_id").
  BioloidBus(const std::string& port, int baud, int sensor_id, double ir_range, int timeout_ms);
  // Torque off (the bus's destructor sends it).
  ~BioloidBus();

  // Before an episode: the start pose as goals, then torque on (the simulator then puts the
  // robot at its start); the first reading.
  BusReading start(const Eigen::VectorXd& pose);
  // One control cycle of `dt`: the goals sent, then (when `pace`) the rest of the cycle waited
  // out on the wall clock, then the reading. `warnings`: one per clamped target. Throws
  // dynamixel::BusError naming the servo.
  BusReading cycle(const Eigen::VectorXd& goals, double dt, bool pace,
                   std::vector<std::string>& warnings);
  void torqueOff();
  const std::string& port() const { return port_; }

 private:
  BusReading read();

  std::string port_;
  int sensor_id_;
  double ir_range_;
  std::unique_ptr<dynamixel::Bus> bus_;
  std::vector<std::uint8_t> ids_;
  std::chrono::steady_clock::time_point deadline_;
};

}  // namespace skygraph::bioloid
