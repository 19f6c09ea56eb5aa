// A serial port for the servo bus: POSIX termios in raw mode, every read bounded by a timeout,
// refused with a message naming the path when it is missing, busy or not a terminal.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "drivers/dynamixel/packet.h"

namespace skygraph::dynamixel {

class SerialError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The baud rates the driver accepts (the AX-12 runs from 57600 up to its default 1,000,000).
constexpr int kMinBaud = 57600;
constexpr int kMaxBaud = 1000000;

class SerialPort {
 public:
  // Opens `path` for this process alone (flock and TIOCEXCL) at `baud`.
  SerialPort(const std::string& path, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Writes all of `b` or throws (a line that takes no bytes for `timeout_ms` is an error).
  void write(const Bytes& b, int timeout_ms = 100);
  // Up to `max` bytes that arrive within `timeout_ms`; 0 when none came in time.
  std::size_t read(std::uint8_t* buf, std::size_t max, int timeout_ms);
  // Drops what has arrived and not been read (stale replies before a new request).
  void discardInput();

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  int baud() const { return baud_; }

 private:
  std::string path_;
  int baud_;
  int fd_ = -1;
};

// The line's baud rate, set and read as a number through Linux's termios2 (BOTHER), which takes
// any rate, 1,000,000 and the AX-12's 117647 among them (serial_baud_linux.cpp). Return false
// with errno set when the driver refuses.
bool setLineBaud(int fd, int baud);
bool lineBaud(int fd, int& baud);

}  // namespace skygraph::dynamixel
