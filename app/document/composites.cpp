#include "app/document/composites.h"

#include <QObject>

#include <map>
#include <set>

namespace skygraph::app {

namespace {

std::string nodeOf(const std::string& label) { return label.substr(0, label.rfind('.')); }
std::string portOf(const std::string& label) { return label.substr(label.rfind('.') + 1); }

Json& uiNodes(Json& doc) {
  if (!doc.contains("ui") || !doc["ui"].is_object()) doc["ui"] = Json::object();
  if (!doc["ui"].contains("nodes") || !doc["ui"]["nodes"].is_object())
    doc["ui"]["nodes"] = Json::object();
  return doc["ui"]["nodes"];
}

// A "$name" graph reference, or empty.
std::string reference(const Json& v) {
  if (!v.is_string()) return {};
  const std::string s = v.get<std::string>();
  if (s.size() < 2 || s[0] != '$' || s[1] == '$') return {};
  return s.substr(1);
}

}  // namespace

std::optional<Json> groupNodes(const Json& doc, const QStringList& ids, const QString& qname,
                               const QString& qinstance, QString* error) {
  const std::string name = qname.toStdString(), instance = qinstance.toStdString();
  std::set<std::string> inside;
  for (const QString& id : ids) inside.insert(id.toStdString());
  if (inside.empty()) {
    if (error) *error = QObject::tr("select the nodes to group first");
    return std::nullopt;
  }
  if (doc.contains("composites") && doc["composites"].contains(name)) {
    if (error) *error = QObject::tr("a composite named '%1' exists already").arg(qname);
    return std::nullopt;
  }
  Json out = doc;
  Json def = {{"description", "Grouped from " + std::to_string(inside.size()) + " nodes."},
              {"params", Json::object()}, {"nodes", Json::array()}, {"links", Json::array()},
              {"ports", Json::object()}};
  Json instance_params = Json::object();
  Json kept_nodes = Json::array();
  for (const Json& n : doc.value("nodes", Json::array())) {
    if (!inside.count(n.value("id", ""))) {
      kept_nodes.push_back(n);
      continue;
    }
    if (n.value("type", "") == "EpisodeLoop") {
      if (error) *error = QObject::tr("the EpisodeLoop drives the whole graph and stays outside");
      return std::nullopt;
    }
    if (n.contains("params"))
      for (const auto& [k, v] : n["params"].items()) {
        const std::string ref = reference(v);
        if (ref.empty() || def["params"].contains(ref)) continue;
        // The graph parameter's current value becomes the composite's default; the instance
        // passes the graph parameter in, so nothing changes for the run.
        Json value = 0;
        if (doc.contains("params") && doc["params"].contains(ref)) {
          const Json& decl = doc["params"][ref];
          value = decl.is_object() ? decl.value("value", Json()) : decl;
        }
        def["params"][ref] = value;
        instance_params[ref] = "$" + ref;
      }
    def["nodes"].push_back(n);
  }
  out["nodes"] = kept_nodes;
  Json kept_links = Json::array();
  std::map<std::string, std::string> exported;  // inner label -> exported name
  auto exportName = [&](const std::string& inner) {
    auto it = exported.find(inner);
    if (it != exported.end()) return it->second;
    std::string e = nodeOf(inner) + "_" + portOf(inner);
    for (char& c : e)
      if (c == '/' || c == '.') c = '_';
    def["ports"][e] = inner;
    exported[inner] = e;
    return e;
  };
  for (const Json& l : doc.value("links", Json::array())) {
    const std::string from = l.value("from", ""), to = l.value("to", "");
    const bool a = inside.count(nodeOf(from)) > 0, b = inside.count(nodeOf(to)) > 0;
    if (a && b)
      def["links"].push_back(l);
    else if (a)
      kept_links.push_back({{"from", instance + "." + exportName(from)}, {"to", to}});
    else if (b)
      kept_links.push_back({{"from", from}, {"to", instance + "." + exportName(to)}});
    else
      kept_links.push_back(l);
  }
  out["links"] = kept_links;
  // The instance sits where the group was; the inner layout goes with the definition.
  Json& layout = uiNodes(out);
  double x = 0, y = 0;
  int placed = 0;
  Json inner_layout = Json::object();
  for (const std::string& id : inside)
    if (layout.contains(id)) {
      x += layout[id].value("x", 0.0);
      y += layout[id].value("y", 0.0);
      ++placed;
      inner_layout[id] = layout[id];
      layout.erase(id);
    }
  if (placed) layout[instance] = {{"x", x / placed}, {"y", y / placed}};
  def["ui"] = {{"nodes", inner_layout}};
  Json inst = {{"id", instance}, {"type", name}};
  if (!instance_params.empty()) inst["params"] = instance_params;
  out["nodes"].push_back(inst);
  if (!out.contains("composites") || !out["composites"].is_object()) out["composites"] = Json::object();
  out["composites"][name] = def;
  return out;
}

std::optional<Json> ungroupNode(const Json& doc, const QString& qinstance, const Json& def,
                                QString* error) {
  const std::string instance = qinstance.toStdString();
  Json out = doc;
  Json inst;
  Json kept = Json::array();
  std::set<std::string> ids;
  for (const Json& n : doc.value("nodes", Json::array())) {
    ids.insert(n.value("id", ""));
    if (n.value("id", "") == instance)
      inst = n;
    else
      kept.push_back(n);
  }
  if (inst.is_null() || !def.is_object()) {
    if (error) *error = QObject::tr("'%1' is not an instance of a composite defined here").arg(qinstance);
    return std::nullopt;
  }
  // The values the instance runs with: the definition's defaults, overridden by the instance.
  Json values = Json::object();
  const Json def_params = def.value("params", Json::object());
  for (const auto& [k, v] : def_params.items())
    values[k] = v.is_object() ? v.value("value", Json()) : v;
  const Json inst_params = inst.value("params", Json::object());
  for (const auto& [k, v] : inst_params.items()) values[k] = v;
  std::map<std::string, std::string> rename;  // inner id -> new id
  for (const Json& n : def.value("nodes", Json::array())) {
    std::string id = instance + "_" + n.value("id", "");
    for (int i = 2; ids.count(id); ++i) id = instance + "_" + n.value("id", "") + std::to_string(i);
    ids.insert(id);
    rename[n.value("id", "")] = id;
    Json copy = n;
    copy["id"] = id;
    if (copy.contains("params"))
      for (auto& [k, v] : copy["params"].items()) {
        const std::string ref = reference(v);
        if (!ref.empty() && values.contains(ref)) v = values[ref];
      }
    kept.push_back(copy);
  }
  out["nodes"] = kept;
  auto inner = [&](const std::string& label) {
    auto it = rename.find(nodeOf(label));
    return it == rename.end() ? label : it->second + "." + portOf(label);
  };
  // Exported port -> the inner ports it stands for.
  std::map<std::string, std::vector<std::string>> ports;
  const Json def_ports = def.value("ports", Json::object());
  for (const auto& [name, target] : def_ports.items()) {
    if (target.is_string()) ports[name].push_back(inner(target));
    if (target.is_array())
      for (const Json& t : target)
        if (t.is_string()) ports[name].push_back(inner(t));
  }
  Json links = Json::array();
  for (const Json& l : def.value("links", Json::array()))
    links.push_back({{"from", inner(l.value("from", ""))}, {"to", inner(l.value("to", ""))}});
  for (const Json& l : doc.value("links", Json::array())) {
    const std::string from = l.value("from", ""), to = l.value("to", "");
    if (nodeOf(from) == instance) {
      for (const auto& f : ports[portOf(from)]) links.push_back({{"from", f}, {"to", to}});
    } else if (nodeOf(to) == instance) {
      for (const auto& t : ports[portOf(to)]) links.push_back({{"from", from}, {"to", t}});
    } else {
      links.push_back(l);
    }
  }
  out["links"] = links;
  // Inner nodes spread around where the instance was.
  Json& layout = uiNodes(out);
  const double x0 = layout.contains(instance) ? layout[instance].value("x", 0.0) : 0.0;
  const double y0 = layout.contains(instance) ? layout[instance].value("y", 0.0) : 0.0;
  layout.erase(instance);
  const Json inner_layout = def.contains("ui") ? def["ui"].value("nodes", Json::object()) : Json::object();
  int i = 0;
  for (const auto& [old_id, new_id] : rename) {
    if (inner_layout.contains(old_id))
      layout[new_id] = inner_layout[old_id];
    else
      layout[new_id] = {{"x", x0 + 280.0 * (i % 3)}, {"y", y0 + 200.0 * (i / 3)}};
    ++i;
  }
  return out;
}

}  // namespace skygraph::app
