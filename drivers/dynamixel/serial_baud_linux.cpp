// Kept apart: <asm/termbits.h> declares its own struct termios, which <termios.h> would clash with.
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include "drivers/dynamixel/serial_port.h"

namespace skygraph::dynamixel {

bool setLineBaud(int fd, int baud) {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) return false;
  t.c_cflag &= ~(CBAUD | (CBAUD << IBSHIFT));
  t.c_cflag |= BOTHER | (BOTHER << IBSHIFT);
  t.c_ispeed = static_cast<speed_t>(baud);
  t.c_ospeed = static_cast<speed_t>(baud);
  return ioctl(fd, TCSETS2, &t) == 0;
}

bool lineBaud(int fd, int& baud) {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) return false;
  baud = static_cast<int>(t.c_ospeed);
  return true;
}

}  // namespace skygraph::dynamixel
