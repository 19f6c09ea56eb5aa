// A running graph: module instances, their links, and the structure changes made while it runs.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <variant>
#include <vector>

#include "engine/core/json_value.h"
#include "engine/core/module.h"
#include "engine/core/registry.h"

namespace skygraph {

struct Link {
  PortBase* from = nullptr;
  PortBase* to = nullptr;
};

// Structure changes; posted from any thread (the canvas, an LS module), applied at safe points.
struct AddModule {
  std::string id;
  std::string type;
  Json params = Json::object();
};
struct RemoveModule {
  std::string id;
};
struct Connect {
  std::string from;  // "node.port"
  std::string to;
};
struct Disconnect {
  std::string from;
  std::string to;
};
using StructureChange = std::variant<AddModule, RemoveModule, Connect, Disconnect>;

// Receives what the graph publishes: structure changes (applied or refused) and warnings.
// Each event is a JSON object with at least "type"; the runner writes them to events.jsonl.
class GraphListener {
 public:
  virtual ~GraphListener() = default;
  virtual void onGraphEvent(const Json& event) = 0;
};

class Graph {
 public:
  explicit Graph(const NodeRegistry& registry, std::uint64_t seed = 1);
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  const NodeRegistry& registry() const { return registry_; }
  std::uint64_t seed() const { return seed_; }
  // Gives every module the stream of `seed` (before a run starts).
  void reseed(std::uint64_t seed);

  // Takes a module made by the registry, gives it its id and its random stream.
  Module& add(std::unique_ptr<Module> module, const std::string& id);
  Module* find(std::string_view id) const;
  const std::vector<std::unique_ptr<Module>>& modules() const { return modules_; }
  void remove(std::string_view id);

  PortBase* findPort(std::string_view label) const;  // "node.port"
  std::optional<std::string> connect(PortBase& from, PortBase& to);
  std::optional<std::string> connect(std::string_view from, std::string_view to);
  bool disconnect(std::string_view from, std::string_view to);
  const std::vector<Link>& links() const { return links_; }

  // Structure while running: post() is thread-safe; applyPending() runs at safe points on the
  // engine's thread and publishes an event per change. `running` is the module whose code calls
  // it (the EpisodeLoop, at its safe points): removing that one is refused, as it would free the
  // code that is running. Modules a batch adds are reset once the whole batch is applied, in the
  // order resetAll() uses, so that a group of modules and their links can be added together.
  void post(StructureChange change);
  void applyPending(const Module* running = nullptr);
  bool hasPending() const;
  // One change, checked like a graph file: a bad one is refused with a reason, never half-made.
  std::optional<std::string> apply(const StructureChange& change);

  void addListener(GraphListener* l);
  void removeListener(GraphListener* l);
  void publish(Json event);
  void publishWarning(const Module& m, const std::string& message);
  void publishNote(const Module& m, const std::string& message);

  // Where the run loop stands, stamped on published events.
  void setClock(long episode, long step) {
    episode_ = episode;
    step_ = step;
  }
  long episode() const { return episode_; }

  // The structure as plain data, for checkpoints: nodes with their parameter values, and links.
  Json structure() const;

  // Calls every module's reset(), each after the modules whose out-ports it reads, so that a
  // module may size itself from what its inputs offer (a learner from its action set's size).
  void resetAll();

  // Modules that write files write them here, and only here: a graph file cannot choose a path
  // outside the run directory. Empty when the graph is not part of a run.
  void setRunDirectory(std::filesystem::path dir) { run_dir_ = std::move(dir); }
  // `relative` inside the run directory, or nothing (and why) for an absolute path, one that
  // climbs out with "..", or when there is no run directory.
  // The run's own files and folders (episodes.csv, checkpoints/, ...) are refused too.
  std::optional<std::filesystem::path> outputPath(const std::string& relative,
                                                  std::string& why) const;
  // Writes a module's output file at outputPath(relative), atomically and never through a
  // symlink. Returns the path written, or nothing (and why).
  std::optional<std::filesystem::path> writeOutput(const std::string& relative,
                                                   std::string_view data, std::string& why) const;

 private:
  const NodeRegistry& registry_;
  std::uint64_t seed_;
  std::vector<std::unique_ptr<Module>> modules_;
  // find() by hash: a graph of 100,000 modules loads in linear time.
  std::unordered_map<std::string, Module*> by_id_;
  std::vector<Link> links_;
  std::vector<GraphListener*> listeners_;
  mutable std::mutex pending_mutex_;
  std::vector<StructureChange> pending_;
  // Read at every control step: a flag, so that the common case takes no lock.
  std::atomic<bool> has_pending_{false};
  long episode_ = 0;
  long step_ = 0;
  const Module* running_ = nullptr;  // applyPending()'s caller, while it applies
  std::vector<std::string>* batch_added_ = nullptr;  // ids the applying batch added
  // resetAll() over `only` (all modules when null): sources among them first.
  void resetInOrder(const std::unordered_set<const Module*>* only);
  std::filesystem::path run_dir_;
};

// "node.port" -> ("node", "port"); node ids may contain '/', port names may not contain '.'.
bool splitPortLabel(std::string_view label, std::string& node, std::string& port);

// Ids are what the canvas, files and events name a node by: letters, digits, '_', '-', and '/'
// between the levels of composites.
bool isValidNodeId(std::string_view id);

}  // namespace skygraph
