#include "drivers/dynamixel/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace skygraph::dynamixel {

namespace {
std::string why() {
  return std::strerror(errno);
}
const char* const kHungUp = "the line hung up (adapter unplugged or simulator ended)";
}  // namespace

SerialPort::SerialPort(const std::string& path, int baud) : path_(path), baud_(baud) {
  if (baud < kMinBaud || baud > kMaxBaud)
    throw SerialError("serial port " + path + ": baud rate " + std::to_string(baud) +
                      " is outside " + std::to_string(kMinBaud) + ".." + std::to_string(kMaxBaud));
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    if (errno == ENOENT) throw SerialError("serial port " + path + " does not exist");
    if (errno == EBUSY)
      throw SerialError("serial port " + path + " is busy: another program holds it open");
    if (errno == EACCES)
      throw SerialError("serial port " + path +
                        ": permission denied (is this user in the 'dialout' group?)");
    throw SerialError("serial port " + path + ": cannot open: " + why());
  }
  auto fail = [&](const std::string& text) {
    ::close(fd_);
    fd_ = -1;
    throw SerialError("serial port " + path + ": " + text);
  };
  if (!::isatty(fd_)) fail("not a terminal device");
  // flock stops another driver even when run as root, whom TIOCEXCL does not stop.
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
    fail(errno == EWOULDBLOCK ? "busy: another program holds it open" : "cannot lock: " + why());
  ::ioctl(fd_, TIOCEXCL);
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) fail("cannot read its settings: " + why());
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS);
  t.c_iflag &= ~(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) fail("cannot set raw mode: " + why());
  if (!setLineBaud(fd_, baud))
    fail("the driver refuses baud rate " + std::to_string(baud) + ": " + why());
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ < 0) return;
  // A pseudo-terminal outlives this fd (the simulator holds its other end): leave it open to
  // the next driver.
  ::ioctl(fd_, TIOCNXCL);
  ::close(fd_);
}

void SerialPort::write(const Bytes& b, int timeout_ms) {
  std::size_t done = 0;
  while (done < b.size()) {
    const ssize_t n = ::write(fd_, b.data() + done, b.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EIO) throw SerialError("serial port " + path_ + ": " + kHungUp);
    if (n < 0 && errno != EAGAIN)
      throw SerialError("serial port " + path_ + ": write failed: " + why());
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r == 0)
      throw SerialError("serial port " + path_ + ": the line took no bytes for " +
                        std::to_string(timeout_ms) + " ms");
    if (r < 0 && errno != EINTR) throw SerialError("serial port " + path_ + ": " + why());
  }
}

std::size_t SerialPort::read(std::uint8_t* buf, std::size_t max, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  int r;
  do r = ::poll(&p, 1, timeout_ms);
  while (r < 0 && errno == EINTR);
  if (r < 0) throw SerialError("serial port " + path_ + ": " + why());
  if (r == 0) return 0;
  if (p.revents & POLLHUP) throw SerialError("serial port " + path_ + ": " + kHungUp);
  if (p.revents & (POLLERR | POLLNVAL))
    throw SerialError("serial port " + path_ + ": the device reports an error");
  const ssize_t n = ::read(fd_, buf, max);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  if (n == 0 || errno == EIO) throw SerialError("serial port " + path_ + ": " + kHungUp);
  throw SerialError("serial port " + path_ + ": read failed: " + why());
}

void SerialPort::discardInput() {
  ::tcflush(fd_, TCIFLUSH);
}

}  // namespace skygraph::dynamixel
