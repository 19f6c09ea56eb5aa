// What a check found wrong, each with where it is: file:line:column: message.
#pragma once

#include <string>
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

}  // namespace skygraph
