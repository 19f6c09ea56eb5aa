// Value types that travel through ports, and the registry that names them.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace skygraph {

// A type's identity is the address of its TypeInfo; names are for files, messages and the canvas.
struct TypeInfo {
  std::string name;
  std::string help;
};
using TypeId = const TypeInfo*;

// Specialize through SKYGRAPH_TYPE; a port of an unregistered C++ type does not compile.
template <class T>
struct TypeTag;

template <class T>
TypeId typeOf() {
  return &TypeTag<T>::info;
}

// Every type that some registered port or parameter uses, in registration order.
class TypeRegistry {
 public:
  static TypeRegistry& instance();
  void add(TypeId t);
  const std::vector<TypeId>& all() const { return types_; }
  TypeId find(const std::string& name) const;

 private:
  std::vector<TypeId> types_;
};

#define SKYGRAPH_TYPE(CppType, Name, Help)              \
  template <>                                           \
  struct skygraph::TypeTag<CppType> {                   \
    static inline const skygraph::TypeInfo info{Name, Help}; \
  }

// The payload of an event that carries nothing; a slot of this type accepts any signal.
struct Trigger {};

// A discrete action, kept apart from plain integers so a counter can't be wired into a policy.
struct ActionIndex {
  int value = 0;
};

// The run loop's event payloads.
struct EpisodeInfo {
  long episode = 0;
};

struct StepInfo {
  long episode = 0;
  long step = 0;     // control steps done before this one in the episode
  double time = 0;   // simulated seconds at the start of this step
  double dt = 0;     // control step length in seconds
};

struct EpisodeResult {
  long episode = 0;
  double total_return = 0;  // undiscounted sum of rewards
  long steps = 0;
  long actions = 0;
  double sim_time = 0;
  std::string end_reason;   // "finished", "max_time", "max_steps", "stopped"
};

// Why an episode ends, sent by whichever module decides it (a task, an environment).
struct EpisodeEnd {
  std::string reason;
};

// A time limit or a stop cuts an episode short; any other reason ("goal", "out_of_plane",
// "finished", a fall) ends it in a terminal state.
inline bool isTruncation(const std::string& end_reason) {
  return end_reason == "max_time" || end_reason == "max_steps" || end_reason == "stopped";
}

}  // namespace skygraph

SKYGRAPH_TYPE(skygraph::Trigger, "trigger", "An event with no payload; a trigger slot accepts any signal.");
SKYGRAPH_TYPE(double, "real", "A real number (double precision).");
SKYGRAPH_TYPE(int, "int", "An integer.");
SKYGRAPH_TYPE(bool, "bool", "A truth value.");
SKYGRAPH_TYPE(std::string, "string", "A text.");
SKYGRAPH_TYPE(Eigen::VectorXd, "vector", "A real vector of any size (Eigen::VectorXd).");
SKYGRAPH_TYPE(Eigen::MatrixXd, "matrix", "A real matrix of any size (Eigen::MatrixXd).");
SKYGRAPH_TYPE(std::vector<double>, "real_list", "A list of reals.");
SKYGRAPH_TYPE(skygraph::ActionIndex, "action", "The index of a discrete action.");
SKYGRAPH_TYPE(skygraph::EpisodeInfo, "episode_info", "Episode number, sent when an episode starts.");
SKYGRAPH_TYPE(skygraph::StepInfo, "step_info", "Episode, step index, time and dt of a control step.");
SKYGRAPH_TYPE(skygraph::EpisodeResult, "episode_result",
              "Return, steps, actions, simulated time and end reason of a finished episode.");
SKYGRAPH_TYPE(skygraph::EpisodeEnd, "episode_end", "A request to end the episode, with its reason.");
