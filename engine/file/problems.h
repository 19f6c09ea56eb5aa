// What a check found wrong, each with where it is: file:line:column: message.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/file/json_source.h"

namespace skygraph {

struct Problem {
  std::string file;
  SourcePos pos;
  std::string message;

  std::string format() const;
};

using Problems = std::vector<Problem>;

std::string formatProblems(const Problems& problems);

// `text` with control characters (C0, DEL, and C1 as UTF-8) written as \xNN or \u00NN, so that
// a string from a file cannot move the cursor, recolor or retitle the terminal it is printed to.
std::string escapeControl(std::string_view text);

}  // namespace skygraph
