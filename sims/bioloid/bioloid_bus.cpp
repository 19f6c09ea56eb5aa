#include "sims/bioloid/bioloid_bus.h"

#include <cmath>
#include <thread>

#include "drivers/dynamixel/bus.h"
#include "sims/bioloid/spider_model.h"

namespace skygraph::bioloid {

namespace dx = dynamixel;

namespace {
// A ping's wait at load: generous, since nothing runs yet.
constexpr int kPingTimeoutMs = 100;
}  // namespace

BioloidBus::BioloidBus(const std::string& port, int baud, int sensor_id, double ir_range,
                       int timeout_ms)
    : port_(port), sensor_id_(sensor_id), ir_range_(ir_range) {
  dx::BusOptions o;
  o.timeout_ms = timeout_ms;
  o.limits = dx::kingSpiderLimits();
  o.max_speed = kAx12NoLoadSpeed;  // as fast as the simulated servos, so both paths compare
  try {
    bus_ = std::make_unique<dx::Bus>(port, baud, o);
  } catch (const dx::SerialError& e) {
    throw BusRefusal("port", e.what());
  }
  std::vector<int> missing;
  for (int id = 1; id <= kJointCount; ++id) {
    ids_.push_back(static_cast<std::uint8_t>(id));
    if (!bus_->ping(static_cast<std::uint8_t>(id), kPingTimeoutMs)) missing.push_back(id);
  }
  const std::string where = " on " + port + " at " + std::to_string(baud) + " baud";
  if (missing.size() == ids_.size())
    throw BusRefusal("baud", "no servo answered" + where +
                                 ": a wrong baud rate, the robot's power off, or no robot there");
  if (!missing.empty()) {
    std::string list;
    for (int id : missing) list += (list.empty() ? "" : ", ") + std::to_string(id);
    throw BusRefusal("port", "servo" + std::string(missing.size() > 1 ? "s " : " ") + list +
                                 " of the King Spider's 1..18 did not answer" + where);
  }
  if (!bus_->ping(static_cast<std::uint8_t>(sensor_id_), kPingTimeoutMs))
    throw BusRefusal("sensor_id", "the AX-S1 sensor (id " + std::to_string(sensor_id_) +
                                      ") did not answer" + where);
  bus_->takeWarnings();
}

BioloidBus::~BioloidBus() = default;

BusReading BioloidBus::read() {
  BusReading r;
  const std::vector<int> positions = bus_->readPresentPositions(ids_);
  r.q.resize(kJointCount);
  for (int j = 0; j < kJointCount; ++j) r.q[j] = dx::radiansFromPosition(positions[j]);
  // IR left, centre, right (26-28) .. obstacle detected (32) in one READ_DATA.
  const dx::Bytes ir = bus_->read(static_cast<std::uint8_t>(sensor_id_), dx::axs1::kIrLeft.address,
                                  dx::axs1::kObstacleDetected.address - dx::axs1::kIrLeft.address + 1);
  const double d = dx::distanceFromIrReading(ir[1]);
  r.distance = std::isfinite(d) ? std::min(d, ir_range_) : ir_range_;
  r.obstacle = ir.back() != 0;
  return r;
}

BusReading BioloidBus::start(const Eigen::VectorXd& pose) {
  std::vector<dx::Goal> goals;
  for (int j = 0; j < kJointCount; ++j) goals.push_back({ids_[j], pose[j], 0});
  bus_->syncWriteGoals(goals);
  bus_->send(dx::writeData(dx::kBroadcastId, dx::ax12::kTorqueEnable.address, {1}));
  deadline_ = std::chrono::steady_clock::now();
  return read();
}

BusReading BioloidBus::cycle(const Eigen::VectorXd& goals, double dt, bool pace,
                             std::vector<std::string>& warnings) {
  std::vector<dx::Goal> g;
  for (int j = 0; j < kJointCount; ++j) g.push_back({ids_[j], goals[j], 0});
  warnings = bus_->syncWriteGoals(g);
  if (pace) {
    // A steady cadence: each cycle ends dt after the last one did, unless a cycle ran late.
    using namespace std::chrono;
    const auto now = steady_clock::now();
    deadline_ += duration_cast<steady_clock::duration>(duration<double>(dt));
    if (deadline_ < now) deadline_ = now;
    std::this_thread::sleep_until(deadline_);
  }
  return read();
}

void BioloidBus::torqueOff() {
  bus_->torqueOffAll();
}

}  // namespace skygraph::bioloid
