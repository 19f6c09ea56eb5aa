// BF set files: what an allocation (spring-damper, dynamics-based) computed, saved so that a
// later run reuses it instead of allocating again.
//
//   {"skygraph_bfs": 1, "dimension": D, "allocation": "...", "state": "...", "bfs": [{"mu": [...],
//    "sigma": [[...], ...]}, ...]}
// "state" (optional) says what the state the BFs live in was (the meaning of the port it came
// from, e.g. "HumanoidDoF joint angles, 3-DoF, state_convention representative").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "nodes/bf/ngnet.h"

namespace skygraph::bf {

// Reads and checks a BF file; on failure returns false with `error` naming the file and what
// is wrong in it (and which BF).
// `state` receives the file's "state" (empty when it has none).
bool readBfFile(const std::filesystem::path& path, std::vector<Gaussian>& bfs, std::string& error,
                std::string* state = nullptr);

// The text of a BF file; `state` is left out when empty.
std::string bfFileText(const std::vector<Gaussian>& bfs, const std::string& allocation,
                       const std::string& state = "");

// Writes atomically (a reader never sees half a file); returns an error text, or empty.
std::string writeBfFile(const std::filesystem::path& path, const std::vector<Gaussian>& bfs,
                        const std::string& allocation, const std::string& state = "");

}  // namespace skygraph::bf
