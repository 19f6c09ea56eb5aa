// The node registry: every module type by name, with its category, help, ports and parameters.
// A module type registers with one line:  registry.add<Counter>();
// where Counter declares   static NodeInfo info() { return {"Counter", "util", "Counts events."}; }
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/json_value.h"
#include "engine/core/module.h"

namespace skygraph {

struct NodeInfo {
  std::string name;
  std::string category;
  std::string help;
};

struct NodeType {
  NodeInfo info;
  std::vector<PortSpec> ports;
  std::vector<ParamSpec> params;
  std::function<std::unique_ptr<Module>()> make;

  const PortSpec* port(const std::string& name) const;
  const ParamSpec* param(const std::string& name) const;
};

class NodeRegistry {
 public:
  template <class M>
  void add() {
    addType(M::info(), [] { return std::unique_ptr<Module>(new M()); });
  }
  void addType(NodeInfo info, std::function<std::unique_ptr<Module>()> make);

  const NodeType* find(const std::string& name) const;
  const std::vector<NodeType>& all() const { return types_; }
  // A new, unconfigured module of a registered type (nullptr if unknown).
  std::unique_ptr<Module> create(const std::string& type) const;

  Json toJson() const;       // for `skygraph-run nodes --json` and the canvas palette
  std::string toText() const;

 private:
  std::vector<NodeType> types_;
};

}  // namespace skygraph
