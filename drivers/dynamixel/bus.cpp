#include "drivers/dynamixel/bus.h"

#include <algorithm>

#include "drivers/dynamixel/status_error.h"
#include "drivers/dynamixel/torque_guard.h"

namespace skygraph::dynamixel {

namespace {
using Clock = std::chrono::steady_clock;

std::string servo(int id) {
  return "servo " + std::to_string(id);
}

int word(const Bytes& b, std::size_t at) {
  return b[at] | (b[at + 1] << 8);
}
}  // namespace

Bus::Bus(const std::string& port, int baud, BusOptions options)
    : port_(port, baud), options_(std::move(options)) {
  if (!guardFd(port_.fd()))
    warnings_.push_back("more than " + std::to_string(kMaxGuardedFds) + " buses are open: " + port +
                        " gets no torque off on signals");
}

Bus::~Bus() {
  try {
    torqueOffAll();
  } catch (const std::exception&) {
    // The line is gone; nothing more can reach the servos from here.
  }
  unguardFd(port_.fd());
}

void Bus::send(const Bytes& packet) {
  try {
    port_.write(packet);
  } catch (const SerialError& e) {
    throw BusError(BusError::Kind::kPort, -1, e.what());
  }
  stats_.bytes_sent += packet.size();
}

Bus::Outcome Bus::awaitReply(std::uint8_t id, int timeout_ms, Packet& reply, std::string& problem) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  int stray = -1;
  std::string garbage;
  std::uint8_t buf[256];
  for (;;) {
    while (auto p = parser_.next()) {
      if (p->id == id) {
        reply = std::move(*p);
        return Outcome::kGot;
      }
      stray = p->id;
    }
    // A broken reply from this servo is known at once: no need to wait out the timeout.
    for (const auto& d : parser_.takeDropped()) {
      ++stats_.dropped;
      if (d.kind == Dropped::Kind::kBadChecksum && d.id == id) {
        problem = servo(id) + ": its reply has a bad checksum";
        return Outcome::kBroken;
      }
      if (d.kind == Dropped::Kind::kBadLength && d.id == id) {
        problem = servo(id) + ": its reply has an impossible length";
        return Outcome::kBroken;
      }
      if (d.kind == Dropped::Kind::kGarbage) garbage = describe(d);
    }
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) break;
    std::size_t n = 0;
    try {
      n = port_.read(buf, sizeof buf, static_cast<int>(left));
    } catch (const SerialError& e) {
      throw BusError(BusError::Kind::kPort, id, e.what());
    }
    stats_.bytes_received += n;
    parser_.feed(buf, n);
  }
  if (const auto part = parser_.partial(); part && part->id == id) {
    problem = servo(id) + ": its reply was cut short (" + std::to_string(part->have) + " of " +
              (part->need ? std::to_string(part->need) : std::string("at least 6")) + " bytes in " +
              std::to_string(timeout_ms) + " ms)";
    return Outcome::kBroken;
  }
  problem = "no answer from " + servo(id) + " within " + std::to_string(timeout_ms) + " ms";
  if (stray >= 0) problem += " (" + servo(stray) + " answered instead)";
  if (!garbage.empty()) problem += "; the line carried " + garbage + " (a wrong baud rate?)";
  return Outcome::kNothing;
}

void Bus::failed(const BusError& e) {
  ++stats_.failures;
  if (++failures_in_a_row_ < options_.stop_after_failures) throw e;
  stopped_ = true;
  std::string off = "torque off was sent to all servos";
  try {
    torqueOffAll();
  } catch (const std::exception& x) {
    off = "torque off could not be sent: " + std::string(x.what());
  }
  throw BusError(e.kind(), e.id(),
                 std::string(e.what()) + "; the bus stopped answering (" +
                     std::to_string(failures_in_a_row_) + " requests in a row failed): " + off +
                     ", and this bus takes no more requests");
}

Packet Bus::request(const Bytes& packet, std::uint8_t id, std::size_t params) {
  if (stopped_)
    throw BusError(BusError::Kind::kStopped, id,
                   port_.path() +
                       ": the bus stopped answering earlier and torque was sent off; "
                       "open it again to go on");
  ++stats_.requests;
  std::string problem;
  BusError::Kind kind = BusError::Kind::kNoAnswer;
  const int tries = 1 + std::max(0, options_.retries);
  for (int t = 0; t < tries; ++t) {
    if (t > 0) ++stats_.retries;
    port_.discardInput();
    parser_.clear();
    send(packet);
    Packet reply;
    const Outcome o = awaitReply(id, options_.timeout_ms, reply, problem);
    if (o == Outcome::kNothing) {
      kind = BusError::Kind::kNoAnswer;
      continue;
    }
    kind = BusError::Kind::kBadReply;
    if (o == Outcome::kBroken) continue;
    if (reply.code & kChecksumError) {  // our packet reached it broken: send it again
      problem = describeStatusError(id, reply.code);
      continue;
    }
    // A servo in error may answer without its data (a range error does): the alarm first.
    if (reply.code == 0 && reply.params.size() != params) {
      problem = servo(id) + ": its reply has " + std::to_string(reply.params.size()) +
                " bytes of data, not " + std::to_string(params);
      continue;
    }
    failures_in_a_row_ = 0;
    if (t > 0) warnings_.push_back(problem + "; it answered on try " + std::to_string(t + 1));
    if (reply.code != 0)
      throw BusError(BusError::Kind::kServoAlarm, id, describeStatusError(id, reply.code),
                     std::move(reply));
    return reply;
  }
  failed(BusError(kind, id,
                  problem + " (" + std::to_string(tries) + (tries == 1 ? " try" : " tries") +
                      " on " + port_.path() + " at " + std::to_string(port_.baud()) + " baud)"));
  return {};
}

bool Bus::ping(std::uint8_t id, int timeout_ms) {
  if (stopped_) return false;
  ++stats_.requests;
  port_.discardInput();
  parser_.clear();
  send(dynamixel::ping(id));
  Packet reply;
  std::string problem;
  return awaitReply(id, timeout_ms, reply, problem) == Outcome::kGot && reply.params.empty();
}

std::vector<std::uint8_t> Bus::scan(std::uint8_t first, std::uint8_t last, int timeout_ms) {
  if (stopped_) return {};
  // No flush between pings: a reply that comes after its ping's timeout still counts, so a
  // slow line (a USB latency timer, a busy machine) loses no servo.
  port_.discardInput();
  parser_.clear();
  std::vector<std::uint8_t> found;
  auto take = [&](int pinged) {
    bool answered = false;
    while (auto p = parser_.next())
      if (p->params.empty() && p->id >= first && p->id <= pinged) {
        found.push_back(p->id);
        answered = answered || p->id == pinged;
      }
    stats_.dropped += parser_.takeDropped().size();
    return answered;
  };
  auto listen = [&](int pinged, int ms) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(ms);
    std::uint8_t buf[256];
    while (!take(pinged)) {
      const auto left =
          std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) return;
      std::size_t n = 0;
      try {
        n = port_.read(buf, sizeof buf, static_cast<int>(left));
      } catch (const SerialError& e) {
        throw BusError(BusError::Kind::kPort, pinged, e.what());
      }
      stats_.bytes_received += n;
      parser_.feed(buf, n);
    }
  };
  const int top = std::min<int>(last, kMaxServoId);
  for (int id = first; id <= top; ++id) {
    ++stats_.requests;
    send(dynamixel::ping(static_cast<std::uint8_t>(id)));
    listen(id, timeout_ms);
  }
  listen(top, timeout_ms);  // the last late replies
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

Bytes Bus::read(std::uint8_t id, std::uint8_t address, std::uint8_t count) {
  return request(readData(id, address, count), id, count).params;
}

void Bus::write(std::uint8_t id, std::uint8_t address, const Bytes& data) {
  request(writeData(id, address, data), id, 0);
}

int Bus::readWord(std::uint8_t id, Field f) {
  return word(read(id, f.address, 2), 0);
}

std::vector<std::string> Bus::syncWriteGoals(const std::vector<Goal>& goals) {
  std::vector<std::string> warnings;
  std::vector<SyncWriteEntry> entries;
  entries.reserve(goals.size());
  for (const Goal& g : goals) {
    std::string w;
    const double angle = options_.limits.clamp(g.id, g.angle, w);
    if (!w.empty()) {
      warnings.push_back(std::move(w));
      ++stats_.clamped_targets;
    }
    const double speed = g.speed > 0 ? std::min(g.speed, options_.max_speed) : options_.max_speed;
    const int p = positionFromRadians(angle);
    const int s = movingSpeedFromRadPerSec(speed);
    entries.push_back({g.id,
                       {static_cast<std::uint8_t>(p & 0xFF), static_cast<std::uint8_t>(p >> 8),
                        static_cast<std::uint8_t>(s & 0xFF), static_cast<std::uint8_t>(s >> 8)}});
  }
  send(syncWrite(ax12::kGoalPosition.address, 4, entries));
  return warnings;
}

std::vector<int> Bus::readPresentPositions(const std::vector<std::uint8_t>& ids) {
  std::vector<int> positions;
  positions.reserve(ids.size());
  for (std::uint8_t id : ids) positions.push_back(readWord(id, ax12::kPresentPosition));
  return positions;
}

ServoState Bus::readState(std::uint8_t id) {
  Packet reply;
  try {
    reply = request(readData(id, ax12::kPresentPosition.address, 8), id, 8);
  } catch (const BusError& e) {
    if (e.kind() != BusError::Kind::kServoAlarm || e.reply().params.size() != 8) throw;
    reply = e.reply();  // an alarm still carries the readings: report both
  }
  const Bytes& b = reply.params;
  return {id, word(b, 0), word(b, 2), word(b, 4), b[6], b[7], reply.code};
}

IrReading Bus::readIr(std::uint8_t id) {
  const Bytes b = read(id, axs1::kIrLeft.address, 3);
  return {b[0], b[1], b[2]};
}

void Bus::setTorque(std::uint8_t id, bool on) {
  write(id, ax12::kTorqueEnable.address, {static_cast<std::uint8_t>(on ? 1 : 0)});
}

void Bus::torqueOffAll() {
  send(Bytes(kTorqueOffPacket, kTorqueOffPacket + sizeof kTorqueOffPacket));
}

std::vector<std::string> Bus::takeWarnings() {
  std::vector<std::string> w;
  w.swap(warnings_);
  return w;
}

}  // namespace skygraph::dynamixel
