// A module: an algorithm plus its data, with named, typed ports and parameters.
//
// Lifecycle: constructed (ports and parameters declare themselves) -> parameters set from the
// graph file -> configure() checks them together and allocates -> ports linked -> reset() at
// the start of a run -> event handlers run -> saveState()/loadState() around checkpoints.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/json_value.h"
#include "engine/core/param.h"
#include "engine/core/port.h"
#include "engine/core/rng.h"

namespace skygraph {

class Graph;

// A problem configure() found; `param` is empty when it concerns the node as a whole.
struct ConfigProblem {
  std::string param;
  std::string message;
};

class Module {
 public:
  Module() = default;
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  const std::string& id() const { return id_; }
  const std::string& typeName() const { return type_name_; }

  const std::vector<PortBase*>& ports() const { return ports_; }
  PortBase* port(std::string_view name) const;
  const std::vector<ParamBase*>& params() const { return params_; }
  ParamBase* param(std::string_view name) const;

  virtual std::vector<ConfigProblem> configure() { return {}; }
  // Start of a run: initialize learned state, drawing from rng().
  virtual void reset() {}
  // Everything a resumed run needs to continue bit for bit, but the random stream (the engine
  // saves that itself).
  virtual void saveState(Json& /*state*/) const {}
  virtual void loadState(const Json& /*state*/) {}

  Rng& rng() { return rng_; }
  const Rng& rng() const { return rng_; }

  // Where relative input files named by parameters (a BF file, say) are found: the directory
  // of the graph or library file that declared the node. Set before configure().
  void setInputDirectory(std::filesystem::path dir) { input_dir_ = std::move(dir); }
  const std::filesystem::path& inputDirectory() const { return input_dir_; }

 protected:
  // A warning goes to events.jsonl and the app; it does not stop the run.
  void warn(const std::string& message);
  // A note (what a module did, such as a file it wrote) goes to events.jsonl and the app.
  void note(const std::string& message);
  // Stops the run (exit code 3) with a message naming this module and the episode.
  [[noreturn]] void fail(const std::string& message);
  Graph* graph() const { return graph_; }
  // `name` as given when absolute, else inside inputDirectory().
  std::filesystem::path inputPath(const std::string& name) const {
    const std::filesystem::path p(name);
    return p.is_absolute() || input_dir_.empty() ? p : input_dir_ / p;
  }

 private:
  friend class ParamBase;
  friend class PortBase;
  friend class Graph;
  friend class NodeRegistry;
  void declarePort(PortBase* p) { ports_.push_back(p); }
  void declareParam(ParamBase* p) { params_.push_back(p); }

  std::string id_;
  std::string type_name_;
  std::vector<PortBase*> ports_;
  std::vector<ParamBase*> params_;
  Rng rng_;
  Graph* graph_ = nullptr;
  std::filesystem::path input_dir_;
};

}  // namespace skygraph
