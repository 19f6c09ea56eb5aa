// BF set files: what an allocation (spring-damper, dynamics-based) computed, saved so that a
// later run reuses it instead of allocating again.
//
//   {"skygraph_bfs": 1, "dimension": D, "allocation": "...", "bfs": [{"mu": [...],
//    "sigma": [[...], ...]}, ...]}
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "nodes/bf/ngnet.h"

namespace skygraph::bf {

// Reads and checks a BF file; on failure returns false with `error` naming the file and what
// is wrong in it (and which BF).
bool readBfFile(const std::filesystem::path& path, std::vector<Gaussian>& bfs, std::string& error);

// The text of a BF file.
std::string bfFileText(const std::vector<Gaussian>& bfs, const std::string& allocation);

// Writes atomically (a reader never sees half a file); returns an error text, or empty.
std::string writeBfFile(const std::filesystem::path& path, const std::vector<Gaussian>& bfs,
                        const std::string& allocation);

}  // namespace skygraph::bf
