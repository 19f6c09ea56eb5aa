// A pseudo-terminal pair for the simulated bus: the simulator reads and writes the master, a
// driver opens the slave's path as it would a USB adapter's.
#pragma once

#include <string>

namespace skygraph::busim {

class Pty {
 public:
  // posix_openpt, grantpt, unlockpt; throws std::runtime_error saying which step failed.
  Pty();
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  int master() const { return master_; }
  // Held open by the simulator so that the master does not hang up between drivers, and so
  // that the line's settings (a driver's baud rate) can be read.
  int slave() const { return slave_; }
  const std::string& slavePath() const { return slave_path_; }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

}  // namespace skygraph::busim
