#include "app/cli/operator_keys.h"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <ostream>

#include "drivers/dynamixel/torque_guard.h"
#include "engine/run/operator_controls.h"
#include "engine/run/runner.h"

namespace skygraph {

OperatorKeys::OperatorKeys(std::ostream& err) : err_(err) {
  if (isatty(STDIN_FILENO)) thread_ = std::thread([this] { loop(); });
}

OperatorKeys::~OperatorKeys() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void OperatorKeys::loop() {
  while (!stop_ && !operatorControlsArmed())
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (stop_) return;
  termios saved{};
  const bool raw = tcgetattr(STDIN_FILENO, &saved) == 0;
  if (raw) {
    // Keys arrive one at a time and unechoed; ISIG stays, so Ctrl-C still interrupts the run.
    termios t = saved;
    t.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSANOW, &t);
  }
  err_ << "operator keys: e ends the episode, x emergency stop (torque off, run stopped with a "
          "checkpoint)\n"
       << std::flush;
  while (!stop_) {
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0 || !(p.revents & POLLIN)) continue;
    char c = 0;
    if (::read(STDIN_FILENO, &c, 1) != 1) continue;
    if (c == 'e' || c == 'E') {
      requestOperatorEndEpisode();
      err_ << "\noperator: the episode ends\n" << std::flush;
    } else if (c == 'x' || c == 'X') {
      // Torque off first, from this thread, before anything waits for the control loop.
      dynamixel::torqueOffEveryGuardedBus();
      requestEmergencyStop();
      // Twice, as two Ctrl-C: the episode in progress is cut short and not counted, and the run
      // ends with the checkpoint from before it.
      requestInterrupt();
      requestInterrupt();
      err_ << "\nEMERGENCY STOP: torque off sent to every servo; the run stops\n" << std::flush;
    }
  }
  if (raw) tcsetattr(STDIN_FILENO, TCSANOW, &saved);
}

}  // namespace skygraph
