#include "engine/core/link_check.h"

namespace skygraph {
namespace {

std::string describe(const LinkEnd& e) {
  return "'" + e.label + "' (" + portKindName(e.spec->kind) + " " + e.spec->type->name + ")";
}

bool isSource(PortKind k) { return k == PortKind::DataOut || k == PortKind::EventOut; }
bool isEvent(PortKind k) { return k == PortKind::EventOut || k == PortKind::EventIn; }

}  // namespace

std::optional<std::string> checkLink(const LinkEnd& from, const LinkEnd& to) {
  const PortSpec& f = *from.spec;
  const PortSpec& t = *to.spec;
  const std::string both = describe(from) + " to " + describe(to);
  if (!isSource(f.kind))
    return "cannot link " + both + ": a link must start at an out-port or a signal";
  if (isSource(t.kind)) return "cannot link " + both + ": a link must end at an in-port or a slot";
  if (isEvent(f.kind) != isEvent(t.kind))
    return "cannot link " + both + ": " +
           (isEvent(f.kind) ? "a signal links to a slot, not to a data in-port"
                            : "a data out-port links to a data in-port, not to a slot");
  const bool trigger_slot = t.kind == PortKind::EventIn && t.type == typeOf<Trigger>();
  if (f.type != t.type && !trigger_slot)
    return "cannot link " + both + ": types differ (" + f.type->name + " vs " + t.type->name + ")";
  if (t.max_links != kUnlimitedLinks && to.existing_links >= t.max_links)
    return "cannot link " + both + ": '" + to.label + "' takes a single link and already has one";
  return std::nullopt;
}

}  // namespace skygraph
