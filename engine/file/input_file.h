// Reading a file a user named (a graph, a library, a BF file, a checkpoint): only regular files,
// and only up to a size limit, so that /dev/zero, a FIFO or a huge file ends in an error, not a
// hang or an exhausted memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace skygraph {

// The limit of graph and library files, and of every file a node reads.
constexpr std::uintmax_t kMaxInputFileBytes = 16u << 20;

// Reads the whole of `path` into `text`; returns an error text ("it is not a regular file",
// "file too large (...)"), or an empty string on success.
std::string readInputFile(const std::filesystem::path& path, std::uintmax_t max_bytes,
                          std::string& text);
// The same for `name` inside the open folder `dir_fd`, never through a symlink: a run
// directory's own files are read this way.
std::string readInputFileAt(int dir_fd, const std::string& name, std::uintmax_t max_bytes,
                            std::string& text);

}  // namespace skygraph
