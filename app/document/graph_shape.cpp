#include "app/document/graph_shape.h"

#include <algorithm>

#include "engine/file/json_source.h"

namespace skygraph::app {
namespace {

using Result = std::optional<ShapeError>;

Result fail(const std::string& pointer, const std::string& message) {
  return ShapeError{pointer, message};
}

std::string where(const std::string& pointer, const std::string& key) {
  return pointer + "/" + pointerToken(key);
}

// Members that must be strings when present.
Result strings(const Json& obj, const std::string& pointer,
               std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (obj.contains(k) && !obj[k].is_string())
      return fail(where(pointer, k),
                  std::string("\"") + k + "\" must be a string, not " + describeJson(obj[k]));
  return std::nullopt;
}

Result objectIfPresent(const Json& obj, const std::string& pointer, const char* key) {
  if (obj.contains(key) && !obj[key].is_object())
    return fail(where(pointer, key),
                std::string("\"") + key + "\" must be an object, not " + describeJson(obj[key]));
  return std::nullopt;
}

Result paramsShape(const Json& params, const std::string& pointer) {
  // Graph and composite parameters: a value, or {"value": ..., "help": "..."}.
  for (const auto& [name, decl] : params.items())
    if (decl.is_object())
      if (Result r = strings(decl, where(pointer, name), {"help"})) return r;
  return std::nullopt;
}

Result nodesShape(const Json& body, const std::string& pointer) {
  if (!body.contains("nodes")) return std::nullopt;
  const Json& nodes = body["nodes"];
  if (!nodes.is_array())
    return fail(pointer + "/nodes",
                "\"nodes\" must be a list of nodes, not " + describeJson(nodes));
  for (size_t i = 0; i < nodes.size(); ++i) {
    const std::string p = pointer + "/nodes/" + std::to_string(i);
    const Json& n = nodes[i];
    if (!n.is_object()) return fail(p, "a node must be an object, not " + describeJson(n));
    for (const char* k : {"id", "type"}) {
      if (!n.contains(k)) return fail(p, std::string("a node needs \"") + k + "\"");
      if (!n[k].is_string())
        return fail(where(p, k), std::string("a node's \"") + k + "\" must be a string, not " +
                                     describeJson(n[k]));
    }
    if (Result r = objectIfPresent(n, p, "params")) return r;
  }
  return std::nullopt;
}

Result linksShape(const Json& body, const std::string& pointer) {
  if (!body.contains("links")) return std::nullopt;
  const Json& links = body["links"];
  if (!links.is_array())
    return fail(pointer + "/links",
                "\"links\" must be a list of links, not " + describeJson(links));
  for (size_t i = 0; i < links.size(); ++i) {
    const std::string p = pointer + "/links/" + std::to_string(i);
    const Json& l = links[i];
    if (!l.is_object()) return fail(p, "a link must be an object, not " + describeJson(l));
    for (const char* k : {"from", "to"})
      if (!l.contains(k) || !l[k].is_string())
        return fail(l.contains(k) ? where(p, k) : p,
                    std::string("a link needs \"") + k + "\" as a \"node.port\" string");
  }
  return std::nullopt;
}

Result compositeShape(const Json& def, const std::string& p) {
  if (!def.is_object())
    return fail(p, "a composite must be an object, or the name of a library file");
  if (Result r = strings(def, p, {"description"})) return r;
  for (const char* k : {"params", "ports", "ui"})
    if (Result r = objectIfPresent(def, p, k)) return r;
  if (def.contains("params"))
    if (Result r = paramsShape(def["params"], p + "/params")) return r;
  if (def.contains("ports"))
    for (const auto& [port, target] : def["ports"].items()) {
      const std::string pp = where(p + "/ports", port);
      const bool ok =
          target.is_string() ||
          (target.is_array() && !target.empty() &&
           std::all_of(target.begin(), target.end(), [](const Json& t) { return t.is_string(); }));
      if (!ok)
        return fail(pp, "an exported port names \"node.port\" (or a list of them), not " +
                            describeJson(target));
    }
  if (Result r = nodesShape(def, p)) return r;
  return linksShape(def, p);
}

}  // namespace

std::optional<ShapeError> checkGraphShape(const Json& doc) {
  if (!doc.is_object())
    return fail("", "a graph file must be a JSON object, not " + describeJson(doc));
  if (Result r = strings(doc, "", {"name", "description"})) return r;
  for (const char* k : {"params", "composites", "run", "ui"})
    if (Result r = objectIfPresent(doc, "", k)) return r;
  if (doc.contains("params"))
    if (Result r = paramsShape(doc["params"], "/params")) return r;
  if (Result r = nodesShape(doc, "")) return r;
  if (Result r = linksShape(doc, "")) return r;
  if (doc.contains("composites"))
    for (const auto& [name, def] : doc["composites"].items())
      if (!def.is_string())
        if (Result r = compositeShape(def, where("/composites", name))) return r;
  return std::nullopt;
}

std::optional<ShapeError> checkCompositeShape(const Json& def) {
  return compositeShape(def, "");
}

}  // namespace skygraph::app
