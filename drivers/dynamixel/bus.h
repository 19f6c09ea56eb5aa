// The servo bus: Protocol 1.0 request and reply over a serial port, each reply awaited for a
// bounded time and retried a bounded number of times, errors naming the servo. Safety lives
// here too, so no caller can get around it: goals clamped to the joint limits, speeds to a
// maximum, torque off when the bus is destroyed, on signals (torque_guard.h) and when the bus
// stops answering.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/dynamixel/control_table.h"
#include "drivers/dynamixel/joint_limits.h"
#include "drivers/dynamixel/packet.h"
#include "drivers/dynamixel/serial_port.h"

namespace skygraph::dynamixel {

class BusError : public std::runtime_error {
 public:
  enum class Kind {
    kNoAnswer,    // nothing came back in time (a missing servo, a wrong baud rate)
    kBadReply,    // something came back, but broken: bad checksum, cut short, wrong size
    kServoAlarm,  // the servo answered with error bits set (overload, overheating, ...)
    kStopped,     // the bus stopped answering earlier; torque was sent off
    kPort,        // the serial port itself failed
  };
  BusError(Kind kind, int id, const std::string& message, Packet reply = {})
      : std::runtime_error(message), kind_(kind), id_(id), reply_(std::move(reply)) {}
  Kind kind() const { return kind_; }
  int id() const { return id_; }
  // For kServoAlarm: the reply, whose data may still be used (its error byte in `code`).
  const Packet& reply() const { return reply_; }

 private:
  Kind kind_;
  int id_;
  Packet reply_;
};

struct BusOptions {
  int timeout_ms = 20;  // per reply; a USB adapter's latency timer must be below it
  int retries = 2;      // tries after the first, for no answer and broken replies
  // After this many requests in a row failed every try, the bus sends torque off to all and
  // refuses further requests.
  int stop_after_failures = 3;
  double max_speed = 6.0;  // rad/s, the fastest a goal is approached (the AX-12 tops at 11.9)
  JointLimits limits;      // goals are clamped to these (none: the AX-12's +-150 degrees)
};

// A goal for one servo: angle in rad (0 at the horn's centre), speed in rad/s (0: max_speed).
struct Goal {
  std::uint8_t id = 0;
  double angle = 0;
  double speed = 0;
};

// Present position .. present temperature (addresses 36-43) in the control table's units.
struct ServoState {
  int id = 0;
  int position = 0;     // 0..1023
  int speed = 0;        // bit 10: clockwise
  int load = 0;         // bit 10: clockwise
  int voltage = 0;      // tenths of a volt
  int temperature = 0;  // degrees Celsius
  std::uint8_t error = 0;
};

// An AX-S1's three IR readings (0..255, brighter when closer).
struct IrReading {
  int left = 0;
  int center = 0;
  int right = 0;
};

struct BusStats {
  std::size_t requests = 0;
  std::size_t retries = 0;
  std::size_t failures = 0;  // requests that failed every try
  std::size_t bytes_sent = 0;
  std::size_t bytes_received = 0;
  std::size_t dropped = 0;  // packets and garbage runs the parser threw away
  std::size_t clamped_targets = 0;
};

class Bus {
 public:
  // Opens the port (SerialError when it cannot) and guards it with torque off on signals.
  Bus(const std::string& port, int baud, BusOptions options = {});
  // Torque off for every servo (a broadcast: it needs no answer).
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // The reply of servo `id` to `packet`, with `params` parameters; BusError when none came,
  // after the retries.
  Packet request(const Bytes& packet, std::uint8_t id, std::size_t params);
  // Sends a packet nobody answers (broadcast, SYNC_WRITE, ACTION).
  void send(const Bytes& packet);

  // True when `id` answers a PING within `timeout_ms` (one try; a scan's silence is normal).
  bool ping(std::uint8_t id, int timeout_ms);
  std::vector<std::uint8_t> scan(std::uint8_t first, std::uint8_t last, int timeout_ms);

  Bytes read(std::uint8_t id, std::uint8_t address, std::uint8_t count);
  void write(std::uint8_t id, std::uint8_t address, const Bytes& data);
  int readWord(std::uint8_t id, Field f);

  // One SYNC_WRITE of goal position and moving speed (addresses 30-33) for every goal, each
  // clamped to its limits first. Returns the warnings of this call, one per clamped target.
  std::vector<std::string> syncWriteGoals(const std::vector<Goal>& goals);
  // One READ_DATA of present position per servo (Protocol 1.0 has no sync read on the AX-12).
  std::vector<int> readPresentPositions(const std::vector<std::uint8_t>& ids);
  ServoState readState(std::uint8_t id);
  IrReading readIr(std::uint8_t id = axs1::kDefaultId);

  void setTorque(std::uint8_t id, bool on);
  void torqueOffAll();

  bool stopped() const { return stopped_; }
  const BusStats& stats() const { return stats_; }
  // Problems the bus got over (a retried checksum error, garbage on the line), since last asked.
  std::vector<std::string> takeWarnings();
  const BusOptions& options() const { return options_; }
  SerialPort& port() { return port_; }

 private:
  enum class Outcome { kGot, kNothing, kBroken };
  Outcome awaitReply(std::uint8_t id, int timeout_ms, Packet& reply, std::string& problem);
  void failed(const BusError& e);

  SerialPort port_;
  BusOptions options_;
  PacketParser parser_;
  BusStats stats_;
  std::vector<std::string> warnings_;
  int failures_in_a_row_ = 0;
  bool stopped_ = false;
};

}  // namespace skygraph::dynamixel
