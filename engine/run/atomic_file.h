// Writing files so that a crash leaves either the old file or the new one, never a torn one.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace skygraph {

// Writes `data` to path.tmp, fsyncs it, renames it over `path` and fsyncs the folder.
// Returns an error text, or an empty string on success.
std::string writeFileAtomically(const std::filesystem::path& path, std::string_view data);

bool readWholeFile(const std::filesystem::path& path, std::string& data);

}  // namespace skygraph
