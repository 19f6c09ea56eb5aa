#include "engine/file/problems.h"

namespace skygraph {

std::string Problem::format() const {
  std::string s = file.empty() ? "<graph>" : file;
  if (pos.line > 0) s += ":" + std::to_string(pos.line) + ":" + std::to_string(pos.column);
  return s + ": " + message;
}

std::string formatProblems(const Problems& problems) {
  std::string s;
  for (const auto& p : problems) s += p.format() + "\n";
  return s;
}

}  // namespace skygraph
