#include "engine/run/operator_controls.h"

#include <atomic>

namespace skygraph {

namespace {
std::atomic<bool> g_armed{false};
std::atomic<bool> g_end_episode{false};
std::atomic<bool> g_emergency_stop{false};
}  // namespace

void armOperatorControls() { g_armed = true; }
bool operatorControlsArmed() { return g_armed; }
void requestOperatorEndEpisode() { g_end_episode = true; }
bool takeOperatorEndEpisode() { return g_end_episode.exchange(false); }
void requestEmergencyStop() { g_emergency_stop = true; }
bool emergencyStopRequested() { return g_emergency_stop; }

void clearOperatorControls() {
  g_armed = false;
  g_end_episode = false;
  g_emergency_stop = false;
}

}  // namespace skygraph
