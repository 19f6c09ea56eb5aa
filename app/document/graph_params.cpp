#include "app/document/graph_params.h"

#include <functional>

namespace skygraph::app {
namespace {

// Every node parameter of the graph that reads "$name".
void forEachReference(Json& graph, const std::string& name, const std::function<void(Json&)>& f) {
  const std::string ref = "$" + name;
  auto visit = [&](Json& nodes) {
    if (!nodes.is_array()) return;
    for (Json& n : nodes) {
      if (!n.is_object() || !n.contains("params") || !n["params"].is_object()) continue;
      for (auto& [key, value] : n["params"].items())
        if (value.is_string() && value.get<std::string>() == ref) f(value);
    }
  };
  if (graph.contains("nodes")) visit(graph["nodes"]);
}

}  // namespace

Json renameGraphParameter(const Json& graph, const std::string& from, const std::string& to) {
  Json out = graph;
  if (!out.contains("params") || !out["params"].is_object() || !out["params"].contains(from))
    return out;
  Json decl = out["params"][from];
  out["params"].erase(from);
  out["params"][to] = std::move(decl);
  forEachReference(out, from, [&](Json& v) { v = "$" + to; });
  return out;
}

Json removeGraphParameter(const Json& graph, const std::string& name) {
  Json out = graph;
  if (!out.contains("params") || !out["params"].is_object() || !out["params"].contains(name))
    return out;
  const Json decl = out["params"][name];
  const Json value = decl.is_object() ? decl.value("value", Json()) : decl;
  out["params"].erase(name);
  if (out["params"].empty()) out.erase("params");
  forEachReference(out, name, [&](Json& v) { v = value; });
  return out;
}

}  // namespace skygraph::app
