#include "engine/core/module.h"

#include "engine/core/graph.h"
#include "engine/core/run_failure.h"

namespace skygraph {

PortBase* Module::port(std::string_view name) const {
  for (PortBase* p : ports_)
    if (p->name() == name) return p;
  return nullptr;
}

ParamBase* Module::param(std::string_view name) const {
  for (ParamBase* p : params_)
    if (p->name() == name) return p;
  return nullptr;
}

void Module::warn(const std::string& message) {
  if (graph_) graph_->publishWarning(*this, message);
}

void Module::note(const std::string& message) {
  if (graph_) graph_->publishNote(*this, message);
}

void Module::fail(const std::string& message) { throw RunFailure(id_, message); }

}  // namespace skygraph
