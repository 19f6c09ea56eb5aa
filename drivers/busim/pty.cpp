#include "drivers/busim/pty.h"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace skygraph::busim {

Pty::Pty() {
  auto fail = [this](const std::string& step) {
    const std::string why = std::strerror(errno);
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
    throw std::runtime_error("cannot open a pseudo-terminal: " + step + ": " + why);
  };
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) fail("posix_openpt");
  if (::grantpt(master_) != 0) fail("grantpt");
  if (::unlockpt(master_) != 0) fail("unlockpt");
  char name[128];
  if (::ptsname_r(master_, name, sizeof name) != 0) fail("ptsname_r");
  slave_path_ = name;
  slave_ = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_ < 0) fail("open " + slave_path_);
  // Raw from the start: a slave in its default cooked mode would echo the replies back.
  termios t{};
  if (::tcgetattr(slave_, &t) != 0) fail("tcgetattr");
  ::cfmakeraw(&t);
  if (::tcsetattr(slave_, TCSANOW, &t) != 0) fail("tcsetattr");
  if (::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK) != 0) fail("O_NONBLOCK");
}

Pty::~Pty() {
  ::close(slave_);
  ::close(master_);
}

}  // namespace skygraph::busim
