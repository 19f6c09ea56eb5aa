#include "engine/core/registry.h"

#include <sstream>
#include <stdexcept>


namespace skygraph {

const PortSpec* NodeType::port(const std::string& name) const {
  for (const auto& p : ports)
    if (p.name == name) return &p;
  return nullptr;
}

const ParamSpec* NodeType::param(const std::string& name) const {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

void NodeRegistry::addType(NodeInfo info, std::function<std::unique_ptr<Module>()> make) {
  if (find(info.name)) throw std::logic_error("node type '" + info.name + "' registered twice");
  NodeType t;
  // A prototype tells what the type's ports and parameters are; constructors stay cheap.
  std::unique_ptr<Module> proto = make();
  for (PortBase* p : proto->ports()) {
    t.ports.push_back(p->spec());
    TypeRegistry::instance().add(p->type());
  }
  for (ParamBase* p : proto->params()) {
    t.params.push_back(p->spec());
    TypeRegistry::instance().add(p->spec().type);
  }
  t.info = std::move(info);
  t.make = std::move(make);
  types_.push_back(std::move(t));
}

const NodeType* NodeRegistry::find(const std::string& name) const {
  for (const auto& t : types_)
    if (t.info.name == name) return &t;
  return nullptr;
}

std::unique_ptr<Module> NodeRegistry::create(const std::string& type) const {
  const NodeType* t = find(type);
  if (!t) return nullptr;
  auto m = t->make();
  m->type_name_ = type;
  return m;
}

Json NodeRegistry::toJson() const {
  Json types = Json::array();
  for (TypeId t : TypeRegistry::instance().all())
    types.push_back({{"name", t->name}, {"help", t->help}});
  Json nodes = Json::array();
  for (const auto& t : types_) {
    Json ports = Json::array();
    for (const auto& p : t.ports) {
      Json jp = {{"name", p.name},
                 {"kind", portKindName(p.kind)},
                 {"type", p.type->name},
                 {"help", p.help},
                 {"max_links", p.max_links == kUnlimitedLinks ? Json(nullptr) : Json(p.max_links)}};
      if (p.kind == PortKind::DataIn) jp["required"] = p.required;
      ports.push_back(std::move(jp));
    }
    Json params = Json::array();
    for (const auto& p : t.params) {
      Json jp = {{"name", p.name},
                 {"type", p.type->name},
                 {"default", p.default_value},
                 {"required", p.limits.required},
                 {"help", p.help}};
      if (p.limits.min) jp["min"] = *p.limits.min;
      if (p.limits.max) jp["max"] = *p.limits.max;
      if (!p.limits.unit.empty()) jp["unit"] = p.limits.unit;
      if (!p.limits.choices.empty()) jp["choices"] = p.limits.choices;
      params.push_back(std::move(jp));
    }
    nodes.push_back({{"type", t.info.name},
                     {"category", t.info.category},
                     {"help", t.info.help},
                     {"ports", std::move(ports)},
                     {"params", std::move(params)}});
  }
  return {{"types", std::move(types)}, {"nodes", std::move(nodes)}};
}

std::string NodeRegistry::toText() const {
  std::ostringstream os;
  for (const auto& t : types_) {
    os << t.info.name << "  [" << t.info.category << "]\n    " << t.info.help << "\n";
    for (const auto& p : t.ports) {
      os << "    " << portKindName(p.kind) << " " << p.name << " : " << p.type->name;
      if (p.kind == PortKind::DataIn && !p.required) os << " (optional)";
      os << "  - " << p.help << "\n";
    }
    for (const auto& p : t.params) {
      os << "    param " << p.name << " : " << p.type->name;
      if (p.limits.required)
        os << " (required)";
      else
        os << " = " << p.default_value.dump();
      if (p.limits.min || p.limits.max) os << ", " << formatRange(p.limits.min, p.limits.max);
      if (!p.limits.unit.empty()) os << " " << p.limits.unit;
      os << "  - " << p.help << "\n";
    }
    os << "\n";
  }
  return os.str();
}

}  // namespace skygraph
