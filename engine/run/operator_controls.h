// The operator's controls during a run on a real robot: "end the episode" and the emergency
// stop. A robot node on a port arms them; the CLI (or the app) turns keys into requests; the node
// takes them at its next control step. Process-wide, as the terminal and the robot are.
#pragma once

namespace skygraph {

// A node with a robot on a port asks for the operator's keys (the CLI reads them only then).
void armOperatorControls();
bool operatorControlsArmed();

// From the key reader's thread; the robot node takes them at its next control step.
void requestOperatorEndEpisode();
bool takeOperatorEndEpisode();
void requestEmergencyStop();
bool emergencyStopRequested();

// A new run in the same process starts with none pending and the keys unarmed.
void clearOperatorControls();

}  // namespace skygraph
