#include "drivers/busim/bus_simulator.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <stdexcept>

#include "drivers/busim/first_order_backend.h"
#include "drivers/dynamixel/control_table.h"
#include "drivers/dynamixel/serial_port.h"
#include "drivers/dynamixel/status_error.h"

namespace skygraph::busim {

namespace dx = dynamixel;
namespace ax12 = dynamixel::ax12;
namespace axs1 = dynamixel::axs1;

namespace {

double nowSeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

void putWord(std::vector<std::uint8_t>& t, dx::Field f, int v) {
  t[f.address] = static_cast<std::uint8_t>(v & 0xFF);
  t[f.address + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
}

int getWord(const std::vector<std::uint8_t>& t, dx::Field f) {
  return t[f.address] | (t[f.address + 1] << 8);
}

bool touches(std::uint8_t address, std::size_t n, dx::Field f) {
  return address < f.address + f.size && f.address < address + n;
}

// Present position .. moving: what the servo measures; a write there changes nothing.
bool readOnly(int address) {
  return address >= 36 && address <= 46 && address != 44;
}

}  // namespace

BusSimulator::BusSimulator(SimOptions options, std::unique_ptr<ServoBackend> backend)
    : options_(std::move(options)), backend_(std::move(backend)) {
  if (options_.ids.empty())
    for (int id = 1; id <= 18; ++id) options_.ids.push_back(id);
  for (int id : options_.ids)
    if (id < 0 || id > dx::kMaxServoId || id == options_.sensor_id)
      throw std::invalid_argument("servo id " + std::to_string(id) + " is not a free id 0..253");
  if (!backend_) backend_ = std::make_unique<FirstOrderBackend>(options_.ids, options_.ir);
  if (::pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0)
    throw std::runtime_error("bus simulator: cannot make its wake-up pipe");
  auto add = [&](int id, bool sensor) {
    if (options_.faults.faults_after <= 0 && isMissing(id)) return;
    Device d;
    d.id = id;
    d.sensor = sensor;
    resetTable(d);
    devices_[id] = std::move(d);
  };
  for (int id : options_.ids) add(id, false);
  if (options_.sensor_id >= 0) add(options_.sensor_id, true);
}

BusSimulator::~BusSimulator() {
  stop();
  ::close(wake_[0]);
  ::close(wake_[1]);
}

void BusSimulator::resetTable(Device& d) {
  d.table.assign(ax12::kTableSize, 0);
  auto& t = d.table;
  putWord(t, ax12::kModel, d.sensor ? axs1::kModelNumber : ax12::kModelNumber);
  t[ax12::kFirmware.address] = 24;
  t[ax12::kId.address] = static_cast<std::uint8_t>(d.id);
  t[ax12::kBaudRate.address] = 1;  // 2,000,000 / (1 + 1)
  t[ax12::kReturnDelayTime.address] = 250;
  t[ax12::kStatusReturnLevel.address] = 2;
  t[ax12::kPresentVoltage.address] = 120;
  t[ax12::kPresentTemperature.address] = 35;
  d.has_registered = false;
  if (d.sensor) return;
  putWord(t, ax12::kCwAngleLimit, 0);
  putWord(t, ax12::kCcwAngleLimit, ax12::kPositionMax);
  t[ax12::kHighestLimitTemperature.address] = 70;
  t[ax12::kLowestLimitVoltage.address] = 60;
  t[ax12::kHighestLimitVoltage.address] = 140;
  putWord(t, ax12::kMaxTorque, 1023);
  t[ax12::kAlarmLed.address] = 36;
  t[ax12::kAlarmShutdown.address] = 36;
  t[ax12::kCwComplianceMargin.address] = 1;
  t[ax12::kCcwComplianceMargin.address] = 1;
  t[ax12::kCwComplianceSlope.address] = 32;
  t[ax12::kCcwComplianceSlope.address] = 32;
  putWord(t, ax12::kTorqueLimit, 1023);
  putWord(t, ax12::kPunch, 32);
  refresh(d);
  putWord(t, ax12::kGoalPosition, getWord(t, ax12::kPresentPosition));
}

void BusSimulator::refresh(Device& d) {
  auto& t = d.table;
  if (d.sensor) {
    const IrDistances ir = backend_->irDistances();
    t[axs1::kIrLeft.address] = static_cast<std::uint8_t>(dx::irReadingFromDistance(ir.left));
    t[axs1::kIrCenter.address] = static_cast<std::uint8_t>(dx::irReadingFromDistance(ir.center));
    t[axs1::kIrRight.address] = static_cast<std::uint8_t>(dx::irReadingFromDistance(ir.right));
    t[axs1::kObstacleDetected.address] = ir.obstacle ? 0x07 : 0;  // left, centre, right
    return;
  }
  ServoReading r = backend_->reading(d.id);
  if (d.id == faults().overheat_id) r.temperature = 80;
  if (d.id == faults().overload_id) r.load = 1.0;
  putWord(t, ax12::kPresentPosition, dx::positionFromRadians(r.angle));
  putWord(t, ax12::kPresentSpeed, dx::presentSpeedFromRadPerSec(r.speed));
  putWord(t, ax12::kPresentLoad, dx::presentLoadFromLoad(r.load));
  t[ax12::kPresentVoltage.address] =
      static_cast<std::uint8_t>(std::clamp(static_cast<int>(r.voltage * 10 + 0.5), 0, 255));
  t[ax12::kPresentTemperature.address] =
      static_cast<std::uint8_t>(std::clamp(static_cast<int>(r.temperature + 0.5), 0, 255));
  const bool moving =
      std::abs(getWord(t, ax12::kGoalPosition) - getWord(t, ax12::kPresentPosition)) > 1;
  t[ax12::kMoving.address] = moving ? 1 : 0;
}

BusSimulator::Device* BusSimulator::find(int id) {
  auto it = devices_.find(id);
  // Unplugged (faults_after): it hears nothing and answers nothing.
  if (it == devices_.end() || (!faults().missing.empty() && isMissing(id))) return nullptr;
  return &it->second;
}

std::uint8_t BusSimulator::faultBits(const Device& d) const {
  std::uint8_t e = 0;
  if (d.id == faults().overload_id) e |= dx::kOverloadError;
  if (d.id == faults().overheat_id) e |= dx::kOverheatingError;
  return e;
}

const Faults& BusSimulator::faults() const {
  static const Faults kNone;
  return stats_.packets > static_cast<std::size_t>(std::max(0L, options_.faults.faults_after))
             ? options_.faults
             : kNone;
}

bool BusSimulator::isMissing(int id) const {
  const auto& m = options_.faults.missing;
  return std::find(m.begin(), m.end(), id) != m.end();
}

void BusSimulator::log(const std::string& line) {
  if (log_) log_(line);
}

void BusSimulator::waitMs(int ms) {
  pollfd p{wake_[0], POLLIN, 0};
  ::poll(&p, 1, ms);
}

std::uint8_t BusSimulator::writeTable(Device& d, std::uint8_t address, const dx::Bytes& data) {
  if (data.empty() || address + data.size() > d.table.size()) return dx::kRangeError;
  const std::vector<std::uint8_t> before = d.table;
  for (std::size_t i = 0; i < data.size(); ++i)
    if (!readOnly(address + static_cast<int>(i))) d.table[address + i] = data[i];
  d.table[ax12::kId.address] = static_cast<std::uint8_t>(d.id);  // ids stay as configured
  if (d.sensor) return 0;
  std::uint8_t error = 0;
  if (touches(address, data.size(), ax12::kTorqueEnable)) {
    const bool on = d.table[ax12::kTorqueEnable.address] != 0;
    backend_->setTorque(d.id, on);
    {
      std::lock_guard lock(mutex_);
      torque_writes_.push_back({d.id, on});
      torque_[d.id] = on;
    }
    log("servo " + std::to_string(d.id) + ": torque " + (on ? "on" : "off"));
  }
  if (touches(address, data.size(), ax12::kGoalPosition) ||
      touches(address, data.size(), ax12::kMovingSpeed)) {
    const int goal = getWord(d.table, ax12::kGoalPosition);
    if (goal < getWord(d.table, ax12::kCwAngleLimit) ||
        goal > getWord(d.table, ax12::kCcwAngleLimit) || goal > ax12::kPositionMax) {
      error |= dx::kAngleLimitError;  // the servo keeps its previous goal
      for (int a = ax12::kGoalPosition.address; a < ax12::kGoalPosition.address + 2; ++a)
        d.table[a] = before[a];
    }
    backend_->setGoal(d.id, dx::radiansFromPosition(getWord(d.table, ax12::kGoalPosition)),
                      dx::radPerSecFromMovingSpeed(getWord(d.table, ax12::kMovingSpeed)));
  }
  return error;
}

void BusSimulator::answer(Device& d, std::uint8_t error, const dx::Bytes& params) {
  if (muted_) return;
  dx::Bytes reply = dx::statusPacket(static_cast<std::uint8_t>(d.id),
                                     static_cast<std::uint8_t>(error | faultBits(d)), params);
  ++reply_count_;
  const auto& f = faults();
  if (f.checksum_every > 0 && reply_count_ % static_cast<std::size_t>(f.checksum_every) == 0) {
    reply.back() ^= 0x5A;
    log("servo " + std::to_string(d.id) + ": reply sent with a wrong checksum");
  }
  if (d.id == f.cut_short_id) {
    reply.resize(reply.size() / 2);
    log("servo " + std::to_string(d.id) + ": reply cut short to " + std::to_string(reply.size()) +
        " bytes");
  }
  if (f.late_ms > 0) waitMs(f.late_ms);
  std::size_t done = 0;
  bool flushed = false;
  while (done < reply.size()) {
    const ssize_t n = ::write(pty_.master(), reply.data() + done, reply.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // Nobody reads the line (the driver is gone): drop what waits, once, rather than block.
    if (n < 0 && errno == EAGAIN && !flushed) {
      ::tcflush(pty_.slave(), TCIFLUSH);
      flushed = true;
      continue;
    }
    break;
  }
  std::lock_guard lock(mutex_);
  ++stats_.replies;
  stats_.bytes_out += done;
}

void BusSimulator::handle(const dx::Packet& p) {
  {
    std::lock_guard lock(mutex_);
    ++stats_.packets;
    if (options_.faults.mute_after >= 0 &&
        stats_.packets > static_cast<std::size_t>(options_.faults.mute_after) && !muted_) {
      muted_ = true;
      log("bus muted after " + std::to_string(options_.faults.mute_after) + " packets");
    }
  }
  const double now = nowSeconds();
  if (last_advance_ >= 0) backend_->advance(now - last_advance_);
  last_advance_ = now;

  using I = dx::Instruction;
  const auto instr = static_cast<I>(p.code);
  const auto& q = p.params;
  if (p.id == dx::kBroadcastId) {
    if (instr == I::kSyncWrite && q.size() >= 2) {
      const std::size_t len = q[1];
      if (len == 0 || (q.size() - 2) % (len + 1) != 0) {
        log("SYNC_WRITE with a bad parameter count dropped");
        return;
      }
      for (std::size_t at = 2; at < q.size(); at += len + 1)
        if (Device* d = find(q[at]))
          writeTable(*d, q[0],
                     dx::Bytes(q.begin() + static_cast<long>(at) + 1,
                               q.begin() + static_cast<long>(at + 1 + len)));
      if (touches(q[0], len, ax12::kGoalPosition)) backend_->goalsSynced();
    } else if (instr == I::kWriteData && q.size() >= 2) {
      for (auto& [id, d] : devices_)
        if (find(id)) writeTable(d, q[0], dx::Bytes(q.begin() + 1, q.end()));
      if (touches(q[0], q.size() - 1, ax12::kTorqueEnable) &&
          q[ax12::kTorqueEnable.address - q[0] + 1] != 0)
        backend_->placeAtStart();
    } else if (instr == I::kAction) {
      for (auto& [id, d] : devices_)
        if (d.has_registered) {
          writeTable(d, d.registered_address, d.registered_data);
          d.has_registered = false;
          d.table[ax12::kRegistered.address] = 0;
        }
    }
    return;
  }
  Device* d = find(p.id);
  if (!d) return;
  refresh(*d);
  switch (instr) {
    case I::kPing:
      answer(*d, 0, {});
      return;
    case I::kReadData: {
      if (q.size() != 2) return answer(*d, dx::kInstructionError, {});
      if (q[1] == 0 || q[0] + q[1] > static_cast<int>(d->table.size()))
        return answer(*d, dx::kRangeError, {});
      return answer(*d, 0, dx::Bytes(d->table.begin() + q[0], d->table.begin() + q[0] + q[1]));
    }
    case I::kWriteData:
      if (q.size() < 2) return answer(*d, dx::kInstructionError, {});
      return answer(*d, writeTable(*d, q[0], dx::Bytes(q.begin() + 1, q.end())), {});
    case I::kRegWrite:
      if (q.size() < 2) return answer(*d, dx::kInstructionError, {});
      if (q[0] + q.size() - 1 > d->table.size()) return answer(*d, dx::kRangeError, {});
      d->has_registered = true;
      d->registered_address = q[0];
      d->registered_data.assign(q.begin() + 1, q.end());
      d->table[ax12::kRegistered.address] = 1;
      return answer(*d, 0, {});
    case I::kAction: {
      if (!d->has_registered) return answer(*d, dx::kInstructionError, {});
      d->has_registered = false;
      d->table[ax12::kRegistered.address] = 0;
      return answer(*d, writeTable(*d, d->registered_address, d->registered_data), {});
    }
    case I::kReset:
      resetTable(*d);
      if (!d->sensor) writeTable(*d, ax12::kTorqueEnable.address, {0});
      return answer(*d, 0, {});
    default:
      return answer(*d, dx::kInstructionError, {});
  }
}

void BusSimulator::serveBytes(const std::uint8_t* data, std::size_t n) {
  int line = 0;
  if (dx::lineBaud(pty_.slave(), line) && line != options_.baud) {
    // A UART at another rate sees framing errors, not packets.
    std::lock_guard lock(mutex_);
    stats_.garbled_bytes += n;
    return;
  }
  parser_.feed(data, n);
  while (auto p = parser_.next()) handle(*p);
  for (const auto& drop : parser_.takeDropped()) {
    {
      std::lock_guard lock(mutex_);
      ++stats_.bad_packets;
    }
    // A servo that gets a packet with a bad checksum says so.
    if (drop.kind == dx::Dropped::Kind::kBadChecksum)
      if (Device* d = find(drop.id)) answer(*d, dx::kChecksumError, {});
  }
}

void BusSimulator::run() {
  std::uint8_t buf[512];
  while (!stop_) {
    pollfd fds[2] = {{pty_.master(), POLLIN, 0}, {wake_[0], POLLIN, 0}};
    if (::poll(fds, 2, 200) < 0 && errno != EINTR) break;
    if (fds[1].revents & POLLIN)
      while (::read(wake_[0], buf, sizeof buf) > 0) {
      }
    if (!(fds[0].revents & POLLIN)) continue;
    const ssize_t n = ::read(pty_.master(), buf, sizeof buf);
    if (n <= 0) continue;
    {
      std::lock_guard lock(mutex_);
      stats_.bytes_in += static_cast<std::size_t>(n);
    }
    serveBytes(buf, static_cast<std::size_t>(n));
  }
}

void BusSimulator::requestStop() {
  stop_ = true;
  const char c = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_[1], &c, 1);
}

void BusSimulator::start() {
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void BusSimulator::stop() {
  requestStop();
  if (thread_.joinable()) thread_.join();
}

std::vector<TorqueWrite> BusSimulator::torqueWrites() const {
  std::lock_guard lock(mutex_);
  return torque_writes_;
}

bool BusSimulator::torqueOn(int id) const {
  std::lock_guard lock(mutex_);
  auto it = torque_.find(id);
  return it != torque_.end() && it->second;
}

SimStats BusSimulator::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace skygraph::busim
