// Torque off when the program ends in any way a program can see: each open bus registers its
// file descriptor, and on SIGINT, SIGTERM, SIGSEGV, SIGABRT, SIGBUS, SIGFPE and at exit the
// broadcast "torque enable = 0" packet is written to every one with write(2), which is
// async-signal-safe. Then the signal goes on to the handler that was there before (the run's
// Ctrl-C handler) or, if none, to the default action. SIGKILL cannot be caught: after it the
// servos keep their torque.
#pragma once

#include <cstdint>

namespace skygraph::dynamixel {

// FF FF FE 04 03 18 00 E2: WRITE_DATA to every servo, address 24, value 0.
extern const std::uint8_t kTorqueOffPacket[8];

// At most this many buses are guarded at once; more are refused by guardFd.
constexpr int kMaxGuardedFds = 16;

// Installs the handlers (again, if someone replaced them since) and guards `fd`. False when
// kMaxGuardedFds are guarded already.
bool guardFd(int fd);
void unguardFd(int fd);

// The broadcast torque-off written to every guarded bus now, from any thread (the emergency
// stop's key reader): one write(2) each, never blocked behind a request in progress.
void torqueOffEveryGuardedBus();

}  // namespace skygraph::dynamixel
