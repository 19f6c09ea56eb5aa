#include "engine/sweep/sweep_directory.h"

#include "engine/file/input_file.h"

namespace skygraph {

std::string readSweepDirectory(const std::filesystem::path& dir, Sweep& sweep) {
  const std::filesystem::path file = dir / "sweep.json";
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    return dir.string() +
           " has no sweep.json: it is not a sweep directory (skygraph-run sweep makes one)";
  std::string text;
  if (const std::string e = readInputFile(file, kMaxInputFileBytes, text); !e.empty())
    return file.string() + ": " + e;
  const Json held = Json::parse(text, nullptr, false);
  if (!held.is_object() || !held.contains("source"))
    return file.string() + ": not a sweep directory's sweep.json";
  Sweep s;
  // Graph paths are relative to the sweep file's folder.
  const std::filesystem::path base =
      std::filesystem::path(held.value("file", std::string("./sweep.json"))).parent_path();
  const Problems problems = parseSweep(held["source"].dump(), file.string(), base, s);
  if (!problems.empty()) {
    std::string e = formatProblems(problems);
    if (!e.empty() && e.back() == '\n') e.pop_back();
    return e;
  }
  sweep = std::move(s);
  return {};
}

}  // namespace skygraph
