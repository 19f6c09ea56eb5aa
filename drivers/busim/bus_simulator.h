// The servo-bus simulator: answers Protocol 1.0 on a pseudo-terminal as AX-12 servos and an
// AX-S1 sensor, each with its control table, backed by a ServoBackend; with faults to inject.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/busim/pty.h"
#include "drivers/busim/servo_backend.h"
#include "drivers/dynamixel/packet.h"

namespace skygraph::busim {

struct Faults {
  std::vector<int> missing;  // ids that never answer (as if unplugged)
  int checksum_every = 0;    // every k-th reply carries a wrong checksum (0: none)
  int late_ms = 0;           // every reply waits this long before it is sent
  int overload_id = -1;      // this servo reports overload in every status
  int overheat_id = -1;      // this servo reports overheating (and 80 degrees C)
  int cut_short_id = -1;     // this servo's replies lose their second half
  long mute_after = -1;      // after this many packets nothing answers any more (-1: never)
  // The faults above but mute_after start after this many packets (0: from the start), so that
  // a servo can be unplugged or a line go bad in the middle of a run.
  long faults_after = 0;
};

struct SimOptions {
  std::vector<int> ids;  // the servos; empty: the King Spider's 1..18
  int sensor_id = 100;   // the AX-S1; -1: none
  int baud = 1000000;    // bytes at another line rate are garbage to the simulated servos
  Faults faults;
  IrDistances ir;  // the first-order backend's fixed distances
};

struct TorqueWrite {
  int id = 0;
  bool on = false;
};

struct SimStats {
  std::size_t packets = 0;
  std::size_t replies = 0;
  std::size_t garbled_bytes = 0;  // arrived at a baud rate other than the simulator's
  std::size_t bad_packets = 0;    // dropped by the simulator's parser
  std::size_t bytes_in = 0;
  std::size_t bytes_out = 0;
};

class BusSimulator {
 public:
  // Opens the pseudo-terminal; `backend` null: a FirstOrderBackend over the ids.
  explicit BusSimulator(SimOptions options, std::unique_ptr<ServoBackend> backend = nullptr);
  ~BusSimulator();
  BusSimulator(const BusSimulator&) = delete;
  BusSimulator& operator=(const BusSimulator&) = delete;

  const std::string& slavePath() const { return pty_.slavePath(); }
  const SimOptions& options() const { return options_; }

  // Serves until requestStop(), in the calling thread; requestStop is async-signal-safe.
  void run();
  void requestStop();
  // Or in a thread of its own.
  void start();
  void stop();

  // Silences every reply from now on (the bus stops answering); writes are still obeyed.
  void setMuted(bool muted) { muted_ = muted; }
  void setLog(std::function<void(const std::string&)> log) { log_ = std::move(log); }

  // Every torque-enable write received, in order, and each servo's torque now.
  std::vector<TorqueWrite> torqueWrites() const;
  bool torqueOn(int id) const;
  SimStats stats() const;

 private:
  struct Device {
    int id = 0;
    bool sensor = false;
    std::vector<std::uint8_t> table;
    bool has_registered = false;
    std::uint8_t registered_address = 0;
    dynamixel::Bytes registered_data;
  };

  void serveBytes(const std::uint8_t* data, std::size_t n);
  void handle(const dynamixel::Packet& p);
  void answer(Device& d, std::uint8_t error, const dynamixel::Bytes& params);
  std::uint8_t writeTable(Device& d, std::uint8_t address, const dynamixel::Bytes& data);
  void refresh(Device& d);
  void resetTable(Device& d);
  Device* find(int id);
  std::uint8_t faultBits(const Device& d) const;
  // The faults in force now: none until faults_after packets have come.
  const Faults& faults() const;
  bool isMissing(int id) const;
  void waitMs(int ms);
  void log(const std::string& line);

  SimOptions options_;
  std::unique_ptr<ServoBackend> backend_;
  Pty pty_;
  int wake_[2] = {-1, -1};
  std::map<int, Device> devices_;
  dynamixel::PacketParser parser_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> muted_{false};
  std::thread thread_;
  std::function<void(const std::string&)> log_;
  double last_advance_ = -1;
  std::size_t reply_count_ = 0;

  mutable std::mutex mutex_;  // guards what other threads read: the records and stats
  std::vector<TorqueWrite> torque_writes_;
  std::map<int, bool> torque_;
  SimStats stats_;
};

}  // namespace skygraph::busim
