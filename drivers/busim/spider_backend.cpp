#include "drivers/busim/spider_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace skygraph::busim {

namespace {

constexpr double kAmbient = 35.0;  // degrees C, what the simulator's servos report at rest
// A stated first-order heating model, not ROBOTIS's: at stall torque a servo settles 40 C above
// ambient with a time constant of 5 minutes.
constexpr double kStallHeating = 40.0;
constexpr double kThermalTime = 300.0;

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

int joint(int id) {
  return id >= 1 && id <= bioloid::kJointCount ? id - 1 : -1;
}

}  // namespace

SpiderBackend::SpiderBackend(SpiderBackendOptions options) : options_(options) {
  bioloid::SpiderOptions o;
  o.quick_step = options_.quick_step;
  o.wall_x = bioloid::kSensorForward + options_.wall_distance;
  o.ir_max = options_.ir_range;
  model_ = std::make_unique<bioloid::SpiderModel>(o);
  // The BioloidML-crawling start pose (q1 = -q2 = -pi/9), until the node sends its own.
  goals_ = Eigen::VectorXd::Zero(bioloid::kJointCount);
  goals_[0] = -M_PI / 9;
  goals_[1] = M_PI / 9;
  model_->reset(goals_);
  // An AX-12 powers up with its torque off.
  for (int j = 0; j < bioloid::kJointCount; ++j) {
    model_->setTorque(j, false);
    temperature_[j] = kAmbient;
  }
  if (options_.clock == SimClock::kReal) physics_ = std::thread([this] { realClockLoop(); });
}

SpiderBackend::~SpiderBackend() {
  stop_ = true;
  if (physics_.joinable()) physics_.join();
}

void SpiderBackend::setTorque(int id, bool on) {
  std::lock_guard lock(mutex_);
  if (const int j = joint(id); j >= 0) model_->setTorque(j, on);
}

void SpiderBackend::setGoal(int id, double angle, double speed) {
  std::lock_guard lock(mutex_);
  const int j = joint(id);
  if (j < 0) return;
  goals_[j] = angle;
  model_->setTargets(goals_);
  model_->setServoSpeed(j, speed);
}

ServoReading SpiderBackend::reading(int id) const {
  std::lock_guard lock(mutex_);
  ServoReading r;
  const int j = joint(id);
  if (j < 0) return r;
  r.angle = model_->jointAngles()[j];
  r.speed = model_->jointVelocities()[j];
  r.load = std::clamp(model_->jointTorque(j) / bioloid::kAx12StallTorque, -1.0, 1.0);
  r.temperature = temperature_[j];
  return r;
}

IrDistances SpiderBackend::irDistances() const {
  std::lock_guard lock(mutex_);
  const double d = model_->irDistance();
  IrDistances ir{d, d, d};
  ir.obstacle = simulated_ - last_contact_ < options_.cycle;
  return ir;
}

void SpiderBackend::stepLocked(double dt) {
  model_->step(dt);
  simulated_ += dt;
  if (model_->wallContact()) last_contact_ = simulated_;
  for (int j = 0; j < bioloid::kJointCount; ++j) {
    const double load = model_->jointTorque(j) / bioloid::kAx12StallTorque;
    const double settle = kAmbient + kStallHeating * load * load;
    temperature_[j] += dt * (settle - temperature_[j]) / kThermalTime;
  }
}

void SpiderBackend::goalsSynced() {
  if (options_.clock != SimClock::kLockstep) return;
  std::lock_guard lock(mutex_);
  stepLocked(options_.cycle);
}

void SpiderBackend::placeAtStart() {
  std::lock_guard lock(mutex_);
  model_->reset(goals_);
  last_contact_ = -1e9;
}

void SpiderBackend::realClockLoop() {
  const double step = model_->options().time_step;
  const double t0 = now();
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::lock_guard lock(mutex_);
    const double wall = now() - t0;
    double behind = wall - simulated_;
    clock_.max_lag = std::max(clock_.max_lag, behind);
    // A backlog past a second (the machine stalled) is dropped rather than run in one burst
    // that would leave the bus unanswered for its duration.
    if (behind > 1.0) {
      clock_.dropped += behind - step;
      simulated_ = wall - step;
      behind = step;
    }
    const long n = std::lround(std::floor(behind / step));
    if (n > 0) stepLocked(n * step);
    clock_.wall = wall;
    clock_.simulated = simulated_ - clock_.dropped;
  }
}

ClockStats SpiderBackend::clockStats() const {
  std::lock_guard lock(mutex_);
  return clock_;
}

double SpiderBackend::simulatedTime() const {
  std::lock_guard lock(mutex_);
  return simulated_;
}

}  // namespace skygraph::busim
