// Thrown when a run cannot go on (a diverging learner, an unlinked port read); the runner
// writes a checkpoint, reports the module and episode, and exits with code 3.
#pragma once

#include <stdexcept>
#include <string>

namespace skygraph {

class RunFailure : public std::runtime_error {
 public:
  RunFailure(std::string module_id, const std::string& message)
      : std::runtime_error(message), module_id_(std::move(module_id)) {}
  const std::string& moduleId() const { return module_id_; }

 private:
  std::string module_id_;
};

}  // namespace skygraph
