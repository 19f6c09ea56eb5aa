#include "engine/core/port.h"

#include <algorithm>

#include "engine/core/module.h"
#include "engine/core/run_failure.h"

namespace skygraph {

const char* portKindName(PortKind k) {
  switch (k) {
    case PortKind::DataOut: return "out";
    case PortKind::DataIn: return "in";
    case PortKind::EventOut: return "signal";
    case PortKind::EventIn: return "slot";
  }
  return "?";
}

PortBase::PortBase(Module* owner, PortKind kind, TypeId type, std::string name, std::string help,
                   int max_links, bool required)
    : owner_(owner) {
  spec_.name = std::move(name);
  spec_.kind = kind;
  spec_.type = type;
  spec_.help = std::move(help);
  spec_.max_links = max_links;
  spec_.required = required;
  owner->declarePort(this);
}

std::string PortBase::label() const { return owner_->id() + "." + spec_.name; }

void PortBase::link(PortBase& from, PortBase& to) {
  from.peers_.push_back(&to);
  to.peers_.push_back(&from);
  from.onLink(to);
  to.onLink(from);
}

void PortBase::unlink(PortBase& from, PortBase& to) {
  eraseLastMatch(from.peers_, [&](const PortBase* p) { return p == &to; });
  eraseLastMatch(to.peers_, [&](const PortBase* p) { return p == &from; });
  from.onUnlink(to);
  to.onUnlink(from);
}

void throwUnlinkedInPort(const PortBase& port) {
  throw RunFailure(port.owner().id(), "in-port '" + port.label() + "' is read but not linked");
}

}  // namespace skygraph
