#include "drivers/dynamixel/torque_guard.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <mutex>

namespace skygraph::dynamixel {

const std::uint8_t kTorqueOffPacket[8] = {0xFF, 0xFF, 0xFE, 0x04, 0x03, 0x18, 0x00, 0xE2};

namespace {

// fd + 1, so that the zero-initialised array is all empty before any code has run.
std::atomic<int> g_fds[kMaxGuardedFds];
std::mutex g_install_mutex;

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGSEGV, SIGABRT, SIGBUS, SIGFPE};
constexpr int kSignalCount = sizeof kSignals / sizeof kSignals[0];
struct sigaction g_previous[kSignalCount];

void writeTorqueOffToAll() {
  for (auto& slot : g_fds) {
    const int fd = slot.load() - 1;
    if (fd < 0) continue;
    // A short write would leave a half packet on the line; a servo drops it by its checksum.
    [[maybe_unused]] const ssize_t n = ::write(fd, kTorqueOffPacket, sizeof kTorqueOffPacket);
  }
}

int signalIndex(int sig) {
  for (int i = 0; i < kSignalCount; ++i)
    if (kSignals[i] == sig) return i;
  return -1;
}

void onSignal(int sig, siginfo_t* info, void* context) {
  const int saved_errno = errno;
  writeTorqueOffToAll();
  errno = saved_errno;
  const int i = signalIndex(sig);
  const struct sigaction& prev = g_previous[i];
  if (prev.sa_flags & SA_SIGINFO) {
    if (prev.sa_sigaction) prev.sa_sigaction(sig, info, context);
    return;
  }
  if (prev.sa_handler == SIG_IGN) return;
  if (prev.sa_handler != SIG_DFL && prev.sa_handler != nullptr) {
    prev.sa_handler(sig);
    return;
  }
  // No handler before ours: the default action, as if we had not been here. The signal is
  // blocked while we run, so it lands once this handler returns.
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void atExit() {
  writeTorqueOffToAll();
}

void installHandlers() {
  static bool exit_hook = false;
  if (!exit_hook) {
    std::atexit(atExit);
    exit_hook = true;
  }
  for (int i = 0; i < kSignalCount; ++i) {
    struct sigaction current {};
    ::sigaction(kSignals[i], nullptr, &current);
    if ((current.sa_flags & SA_SIGINFO) && current.sa_sigaction == onSignal) continue;
    struct sigaction sa {};
    sa.sa_sigaction = onSignal;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    ::sigaction(kSignals[i], &sa, &g_previous[i]);
  }
}

}  // namespace

bool guardFd(int fd) {
  std::lock_guard lock(g_install_mutex);
  installHandlers();
  for (auto& slot : g_fds) {
    int empty = 0;
    if (slot.compare_exchange_strong(empty, fd + 1)) return true;
  }
  return false;
}

void torqueOffEveryGuardedBus() {
  writeTorqueOffToAll();
}

void unguardFd(int fd) {
  std::lock_guard lock(g_install_mutex);
  for (auto& slot : g_fds) {
    int expected = fd + 1;
    slot.compare_exchange_strong(expected, 0);
  }
}

}  // namespace skygraph::dynamixel
