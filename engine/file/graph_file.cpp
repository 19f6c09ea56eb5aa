#include "engine/file/graph_file.h"

#include <algorithm>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/file/input_file.h"
#include "engine/run/episode_loop.h"

namespace skygraph {

bool migrateGraphDocument(Json& doc, int version, std::string& why) {
  // Step i brings a document of version i+1 to version i+2; none yet, as v1 is the first.
  static const std::vector<void (*)(Json&)> steps = {};
  if (version < 1 || version > kGraphFormatVersion) {
    why = "unknown format version " + std::to_string(version) + " (this build reads versions 1 to " +
          std::to_string(kGraphFormatVersion) + ")";
    return false;
  }
  for (int v = version; v < kGraphFormatVersion; ++v) steps[static_cast<size_t>(v - 1)](doc);
  doc["skygraph"] = kGraphFormatVersion;
  return true;
}

namespace fs = std::filesystem;

std::string readGraphSource(const fs::path& path, const JsonLimits& limits, std::string& text) {
  return readInputFile(path, limits.max_bytes, text);
}

namespace {

struct SourceFile {
  std::string label;
  fs::path dir;
  JsonSource src;
  int depth = 0;
};

struct CompositeDef {
  const SourceFile* file = nullptr;
  std::string pointer;
  const Json* def = nullptr;
};

struct ParamValue {
  Json value;
  const SourceFile* file = nullptr;
  std::string pointer;
};
using ParamScope = std::map<std::string, ParamValue>;

// A node id within one scope (the graph, or one composite instance).
struct ScopeEntry {
  Module* module = nullptr;
  std::string composite;                              // type name, for composite instances
  std::map<std::string, std::vector<PortBase*>> exports;  // exported port -> inner ports
  std::set<std::string> broken_exports;  // their inner ports had problems, reported already
};
using Scope = std::map<std::string, ScopeEntry>;

bool isSource(const PortBase* p) {
  return p->kind() == PortKind::DataOut || p->kind() == PortKind::EventOut;
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = editDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

bool isValidLocalId(const std::string& id) {
  return isValidNodeId(id) && id.find('/') == std::string::npos;
}

class Loader {
 public:
  Loader(const NodeRegistry& registry, const LoadOptions& options, LoadResult& result)
      : registry_(registry), options_(options), result_(result) {}

  void run(const std::string& text, const std::string& label, const fs::path& dir) {
    SourceFile* main = parseFile(text, label, dir, 0, true);
    if (!main) return;
    main_ = main;
    const Json& doc = main->src.value;
    checkKeys(*main, "", {"skygraph", "name", "description", "params", "nodes", "links",
                          "composites", "run", "ui"});
    readHeader(*main);
    ParamScope graph_params = readParamDecls(*main, "/params", "graph parameter");
    applySets(graph_params);
    registerComposites(*main);

    graph_ = std::make_unique<Graph>(registry_, options_.seed);
    Scope scope;
    std::vector<std::string> stack;
    buildScope(*main, "", doc, "", graph_params, scope, stack, "graph parameter");
    checkRequiredLinks();
    checkLoop(*main);
    checkUnusedComposites(graph_params);

    result_.frozen = freeze(doc, graph_params);
    if (result_.problems.empty()) result_.graph = std::move(graph_);
  }

 private:
  void problem(const SourceFile* f, SourcePos pos, std::string message) {
    result_.problems.push_back({f ? f->label : std::string(), pos, std::move(message)});
  }
  void problemAt(const SourceFile& f, const std::string& pointer, std::string message) {
    problem(&f, f.src.at(pointer), std::move(message));
  }
  void problemAtKey(const SourceFile& f, const std::string& pointer, std::string message) {
    problem(&f, f.src.keyAt(pointer), std::move(message));
  }

  SourceFile* parseFile(const std::string& text, const std::string& label, const fs::path& dir,
                        int depth, bool is_main) {
    auto& f = files_.emplace_back();
    f.label = label;
    f.dir = dir;
    f.depth = depth;
    JsonError err;
    if (!parseJsonSource(text, options_.limits, f.src, err)) {
      problem(&f, err.pos, "malformed JSON: " + err.message);
      return nullptr;
    }
    if (!f.src.value.is_object()) {
      problemAt(f, "", std::string("a ") + (is_main ? "graph" : "library") +
                           " file must be a JSON object");
      return nullptr;
    }
    if (!f.src.value.contains("skygraph")) {
      problemAt(f, "", "missing \"skygraph\": the format version (this build writes " +
                           std::to_string(kGraphFormatVersion) + ")");
      return nullptr;
    }
    const Json& v = f.src.value["skygraph"];
    if (!v.is_number_integer()) {
      problemAt(f, "/skygraph", "\"skygraph\" must be the format version as an integer, not " +
                                    describeJson(v));
      return nullptr;
    }
    std::string why;
    // Compared as the 64-bit number it is: narrowed to int first, -4294967295 would read as 1.
    const bool fits = v.is_number_unsigned()
                          ? v.get<std::uint64_t>() >= 1u && v.get<std::uint64_t>() <= 1000u
                          : v.get<std::int64_t>() >= 1 && v.get<std::int64_t>() <= 1000;
    if (!fits) {
      problemAt(f, "/skygraph", "unknown format version " + v.dump() +
                                    " (this build reads versions 1 to " +
                                    std::to_string(kGraphFormatVersion) + ")");
      return nullptr;
    }
    if (!migrateGraphDocument(f.src.value, v.get<int>(), why)) {
      problemAt(f, "/skygraph", why);
      return nullptr;
    }
    return &f;
  }

  void checkKeys(const SourceFile& f, const std::string& pointer,
                 std::initializer_list<const char*> allowed) {
    const Json& obj = f.src.value.at(Json::json_pointer(pointer));
    std::vector<std::string> names(allowed.begin(), allowed.end());
    for (const auto& [key, value] : obj.items()) {
      if (std::find(names.begin(), names.end(), key) == names.end())
        problemAtKey(f, pointer + "/" + pointerToken(key),
                     "unknown key \"" + key + "\"" + didYouMean(key, names) + " (allowed: " +
                         joinNames(names) + ")");
    }
  }

  void readHeader(const SourceFile& f) {
    const Json& doc = f.src.value;
    for (const char* key : {"name", "description"}) {
      if (!doc.contains(key)) continue;
      if (!doc[key].is_string())
        problemAt(f, std::string("/") + key, std::string("\"") + key + "\" must be a string");
    }
    if (doc.contains("name") && doc["name"].is_string()) result_.name = doc["name"];
    if (doc.contains("description") && doc["description"].is_string())
      result_.description = doc["description"];
    if (doc.contains("ui") && !doc["ui"].is_object()) problemAt(f, "/ui", "\"ui\" must be an object");
    if (!doc.contains("run")) return;
    if (!doc["run"].is_object()) {
      problemAt(f, "/run", "\"run\" must be an object");
      return;
    }
    checkKeys(f, "/run", {"episodes", "seed"});
    const Json& run = doc["run"];
    if (run.contains("episodes")) {
      if (!run["episodes"].is_number_integer() || run["episodes"].get<std::int64_t>() < 1)
        problemAt(f, "/run/episodes", "run.episodes must be an integer >= 1");
      else
        result_.default_episodes = run["episodes"].get<long>();
    }
    if (run.contains("seed")) {
      if (!run["seed"].is_number_integer() || run["seed"].get<std::int64_t>() < 0)
        problemAt(f, "/run/seed", "run.seed must be an integer >= 0");
      else
        result_.default_seed = run["seed"].get<std::uint64_t>();
    }
  }

  // A declaration is a plain value or {"value": ..., "help": ...}.
  ParamScope readParamDecls(const SourceFile& f, const std::string& pointer, const char* what) {
    ParamScope scope;
    const Json& doc = f.src.value;
    const auto ptr = Json::json_pointer(pointer);
    if (!doc.contains(ptr)) return scope;
    const Json& decls = doc.at(ptr);
    if (!decls.is_object()) {
      problemAt(f, pointer, std::string(what) + "s must be an object of name: value");
      return scope;
    }
    for (const auto& [name, decl] : decls.items()) {
      const std::string p = pointer + "/" + pointerToken(name);
      if (!isValidLocalId(name)) {
        problemAtKey(f, p, std::string("invalid ") + what + " name '" + name +
                               "' (use letters, digits, '_' and '-')");
        continue;
      }
      if (decl.is_object()) {
        checkKeys(f, p, {"value", "help", "unit"});
        if (!decl.contains("value")) {
          problemAt(f, p, std::string(what) + " '" + name + "' has no \"value\"");
          continue;
        }
        scope[name] = {decl["value"], &f, p + "/value"};
      } else {
        scope[name] = {decl, &f, p};
      }
    }
    return scope;
  }

  void applySets(ParamScope& params) {
    for (const auto& [name, text] : options_.sets) {
      auto it = params.find(name);
      if (it == params.end()) {
        std::vector<std::string> names;
        for (const auto& [n, v] : params) names.push_back(n);
        problem(nullptr, {}, "--set " + name + ": the graph has no parameter '" + name + "'" +
                                 didYouMean(name, names) + " (its parameters: " + joinNames(names) +
                                 ")");
        continue;
      }
      // Through the same reader as files, with the same limits: nesting, size, UTF-8.
      JsonSource src;
      JsonError error;
      Json value;
      if (parseJsonSource(text, options_.limits, src, error)) {
        value = std::move(src.value);
      } else if (error.message.rfind("nested too deep", 0) == 0 ||
                 error.message.rfind("file too large", 0) == 0 ||
                 error.message.rfind("invalid UTF-8", 0) == 0) {
        problem(nullptr, {}, "--set " + name + ": " + error.message);
        continue;
      } else if (!isValidUtf8(text)) {
        problem(nullptr, {}, "--set " + name + ": the value is not valid UTF-8");
        continue;
      } else {
        value = text;  // a bare word is a string
      }
      it->second.value = value;
      it->second.file = nullptr;
      it->second.pointer = "--set " + name;
    }
  }

  void registerComposites(const SourceFile& f) {
    const Json& doc = f.src.value;
    if (!doc.contains("composites")) return;
    const Json& comps = doc["composites"];
    if (!comps.is_object()) {
      problemAt(f, "/composites", "\"composites\" must be an object of name: definition");
      return;
    }
    for (const auto& [name, def] : comps.items()) {
      const std::string p = "/composites/" + pointerToken(name);
      if (!isValidLocalId(name)) {
        problemAtKey(f, p, "invalid composite name '" + name + "'");
        continue;
      }
      if (registry_.find(name)) {
        problemAtKey(f, p, "composite '" + name + "' has the name of a built-in node type");
        continue;
      }
      if (def.is_object()) {
        auto [it, inserted] = composites_.try_emplace(name, CompositeDef{&f, p, &def});
        if (!inserted && it->second.def != &def) {
          const SourcePos first = it->second.file->src.at(it->second.pointer);
          problemAtKey(f, p, "composite '" + name + "' is defined twice (first at " +
                                 it->second.file->label + ":" + std::to_string(first.line) + ":" +
                                 std::to_string(first.column) + ")");
        }
      } else if (def.is_string()) {
        const SourceFile* lib = loadLibrary(f, def.get<std::string>(), p);
        // Asked of the file itself: a composite it defines may have failed for its own reasons.
        // Through a copy: clang 14 cannot capture a structured binding (the fuzz build).
        auto defines = [&, comp = name](const Json& lib_doc) {
          return lib_doc.contains("composites") && lib_doc["composites"].is_object() &&
                 lib_doc["composites"].contains(comp);
        };
        if (lib && !defines(lib->src.value))
          problemAt(f, p, "library '" + def.get<std::string>() + "' defines no composite '" +
                              name + "'");
      } else {
        problemAt(f, p, "composite '" + name +
                            "' must be a definition object or the name of a library file");
      }
    }
  }

  const SourceFile* loadLibrary(const SourceFile& from, const std::string& name,
                                const std::string& pointer) {
    const fs::path path = fs::path(name).is_absolute() ? fs::path(name) : from.dir / name;
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(path, ec);
    auto cached = libraries_.find(canonical.string());
    if (cached != libraries_.end()) return cached->second;
    if (from.depth + 1 > options_.max_library_depth) {
      problemAt(from, pointer, "library files nested too deep (more than " +
                                   std::to_string(options_.max_library_depth) + " levels) at '" +
                                   name + "'");
      return nullptr;
    }
    std::string text;
    const std::string read_error = readFile(path, text);
    if (!read_error.empty()) {
      problemAt(from, pointer, "library file '" + path.string() + "': " + read_error);
      return nullptr;
    }
    SourceFile* lib = parseFile(text, path.string(), path.parent_path(), from.depth + 1, false);
    libraries_[canonical.string()] = lib;
    if (!lib) return nullptr;
    checkKeys(*lib, "", {"skygraph", "name", "description", "composites"});
    registerComposites(*lib);
    return lib;
  }

  std::string readFile(const fs::path& path, std::string& text) {
    return readGraphSource(path, options_.limits, text);
  }

  Json resolveValue(const Json& value, const ParamScope& scope, const SourceFile& f,
                    const std::string& pointer, const char* what, bool& ok) {
    ok = true;
    if (!value.is_string()) return value;
    const std::string s = value.get<std::string>();
    if (s.rfind("$$", 0) == 0) return Json(s.substr(1));  // "$$x" is the text "$x"
    if (s.empty() || s[0] != '$') return value;
    const std::string name = s.substr(1);
    auto it = scope.find(name);
    if (it == scope.end()) {
      std::vector<std::string> names;
      for (const auto& [n, v] : scope) names.push_back(n);
      problemAt(f, pointer, "undefined " + std::string(what) + " '" + s + "'" +
                                didYouMean(name, names));
      ok = false;
      return value;
    }
    return it->second.value;
  }

  // Builds the nodes and links of `scope_doc` (the graph, or a composite definition).
  void buildScope(const SourceFile& f, const std::string& base, const Json& scope_doc,
                  const std::string& prefix, const ParamScope& params, Scope& scope,
                  std::vector<std::string>& stack, const char* param_what) {
    if (scope_doc.contains("nodes")) {
      const Json& nodes = scope_doc["nodes"];
      if (!nodes.is_array()) {
        problemAt(f, base + "/nodes", "\"nodes\" must be a list");
      } else {
        for (size_t i = 0; i < nodes.size(); ++i)
          buildNode(f, base + "/nodes/" + std::to_string(i), nodes[i], prefix, params, scope, stack,
                    param_what);
      }
    }
    if (too_many_) return;
    if (scope_doc.contains("links")) {
      const Json& links = scope_doc["links"];
      if (!links.is_array()) {
        problemAt(f, base + "/links", "\"links\" must be a list");
      } else {
        for (size_t i = 0; i < links.size(); ++i)
          buildLink(f, base + "/links/" + std::to_string(i), links[i], scope);
      }
    }
  }

  void buildNode(const SourceFile& f, const std::string& p, const Json& node,
                 const std::string& prefix, const ParamScope& params, Scope& scope,
                 std::vector<std::string>& stack, const char* param_what) {
    if (too_many_) return;
    if (++instantiated_ > options_.max_modules) {
      too_many_ = true;
      problemAt(f, p,
                "the graph has more than " + std::to_string(options_.max_modules) +
                    " modules once its composites are expanded (the limit; raise it with "
                    "--max-modules)");
      return;
    }
    if (!node.is_object()) {
      problemAt(f, p, "a node must be an object with \"id\" and \"type\"");
      return;
    }
    checkKeys(f, p, {"id", "type", "params", "comment"});
    if (!node.contains("id") || !node["id"].is_string()) {
      problemAt(f, p, "node has no \"id\" string");
      return;
    }
    const std::string id = node["id"];
    const std::string full_id = prefix + id;
    if (!isValidLocalId(id)) {
      problemAt(f, p + "/id", "invalid node id '" + id + "' (use letters, digits, '_' and '-')");
      return;
    }
    if (scope.count(id)) {
      problemAt(f, p + "/id", "duplicate node id '" + id + "'");
      return;
    }
    ScopeEntry& entry = scope[id];
    if (!node.contains("type") || !node["type"].is_string()) {
      problemAt(f, p, "node '" + full_id + "' has no \"type\" string");
      return;
    }
    const std::string type = node["type"];
    const Json no_params = Json::object();
    const Json& node_params = node.contains("params") ? node["params"] : no_params;
    if (!node_params.is_object()) {
      problemAt(f, p + "/params", "params of node '" + full_id + "' must be an object");
      return;
    }

    if (auto c = composites_.find(type); c != composites_.end()) {
      entry.composite = type;
      buildComposite(f, p, full_id, c->second, node_params, params, entry, stack, param_what);
      return;
    }
    const NodeType* nt = registry_.find(type);
    if (!nt) {
      std::vector<std::string> names;
      for (const auto& t : registry_.all()) names.push_back(t.info.name);
      for (const auto& [n, d] : composites_) names.push_back(n);
      problemAt(f, p + "/type", "node '" + full_id + "': unknown node type '" + type + "'" +
                                    didYouMean(type, names));
      return;
    }
    std::unique_ptr<Module> m = registry_.create(type);
    m->setInputDirectory(f.dir);
    const std::string who = "node '" + full_id + "' (" + type + ")";
    bool params_ok = true;
    for (const auto& [name, raw] : node_params.items()) {
      const std::string pp = p + "/params/" + pointerToken(name);
      ParamBase* param = m->param(name);
      if (!param) {
        std::vector<std::string> names;
        for (ParamBase* q : m->params()) names.push_back(q->name());
        problemAtKey(f, pp, who + " has no parameter '" + name + "'" + didYouMean(name, names));
        params_ok = false;
        continue;
      }
      bool ok = true;
      const Json value = resolveValue(raw, params, f, pp, param_what, ok);
      if (!ok) {
        params_ok = false;
        continue;
      }
      if (auto err = param->set(value)) {
        const std::string from = raw.is_string() && raw.get<std::string>().rfind('$', 0) == 0
                                     ? " (value of " + raw.get<std::string>() + ")"
                                     : "";
        problemAt(f, pp, who + ": parameter '" + name + "': " + *err + from);
        params_ok = false;
      }
    }
    for (ParamBase* q : m->params()) {
      if (q->spec().limits.required && !q->isSet() && !node_params.contains(q->name())) {
        problemAt(f, p, who + ": missing required parameter '" + q->name() + "' (" +
                            q->spec().type->name + ": " + q->spec().help + ")");
        params_ok = false;
      }
    }
    if (params_ok) {
      for (const ConfigProblem& cp : m->configure()) {
        const std::string pp = p + "/params/" + pointerToken(cp.param);
        if (!cp.param.empty() && node_params.contains(cp.param))
          problemAt(f, pp, who + ": parameter '" + cp.param + "': " + cp.message);
        else
          problemAt(f, p, who + (cp.param.empty() ? "" : ": parameter '" + cp.param + "'") + ": " +
                              cp.message);
      }
    }
    if (graph_->find(full_id)) {
      problemAt(f, p + "/id", "duplicate node id '" + full_id + "'");
      return;
    }
    entry.module = &graph_->add(std::move(m), full_id);
    node_places_[entry.module] = {&f, p};
  }

  // A composite no node uses is checked as well, as one instance with its own defaults in a
  // graph of its own: the first user to add it to a graph would otherwise be the one to find it
  // broken. Run last: the scratch modules are gone before anything looks modules up again.
  void checkUnusedComposites(const ParamScope& graph_params) {
    const auto used = used_composites_;
    for (const auto& [name, def] : composites_) {
      if (used.count(name)) continue;
      auto scratch = std::make_unique<Graph>(registry_, options_.seed);
      std::swap(graph_, scratch);
      Scope scope;
      std::vector<std::string> stack;
      ScopeEntry& entry = scope[name];
      entry.composite = name;
      buildComposite(*def.file, def.pointer, name, def, Json::object(), graph_params, entry, stack,
                     "graph parameter");
      std::swap(graph_, scratch);
    }
    used_composites_ = used;  // the frozen graph copies only what it uses
  }

  void buildComposite(const SourceFile& f, const std::string& p, const std::string& full_id,
                      const CompositeDef& def, const Json& node_params, const ParamScope& outer,
                      ScopeEntry& entry, std::vector<std::string>& stack, const char* param_what) {
    const std::string& type = entry.composite;
    if (std::find(stack.begin(), stack.end(), type) != stack.end()) {
      std::string chain;
      for (const auto& s : stack) chain += s + " -> ";
      problemAt(f, p + "/type", "composite '" + type + "' includes itself (" + chain + type + ")");
      return;
    }
    if (static_cast<int>(stack.size()) >= options_.max_composite_depth) {
      problemAt(f, p + "/type", "composites nested too deep (more than " +
                                    std::to_string(options_.max_composite_depth) + " levels)");
      return;
    }
    const SourceFile& df = *def.file;
    const Json& d = *def.def;
    if (!checked_defs_.count(def.def)) {
      checked_defs_.insert(def.def);
      checkKeys(df, def.pointer, {"description", "params", "nodes", "links", "ports", "ui"});
    }
    used_composites_[type] = def.def;
    ParamScope inner = readParamDecls(df, def.pointer + "/params", "composite parameter");
    for (const auto& [name, raw] : node_params.items()) {
      const std::string pp = p + "/params/" + pointerToken(name);
      auto it = inner.find(name);
      if (it == inner.end()) {
        std::vector<std::string> names;
        for (const auto& [n, v] : inner) names.push_back(n);
        problemAtKey(f, pp, "node '" + full_id + "' (composite " + type + ") has no parameter '" +
                                name + "'" + didYouMean(name, names));
        continue;
      }
      bool ok = true;
      Json value = resolveValue(raw, outer, f, pp, param_what, ok);
      if (ok) it->second = {value, &f, pp};
    }
    stack.push_back(type);
    Scope inner_scope;
    buildScope(df, def.pointer, d, full_id + "/", inner, inner_scope, stack,
               "composite parameter");
    stack.pop_back();

    if (!d.contains("ports")) return;
    const std::string pp = def.pointer + "/ports";
    if (!d["ports"].is_object()) {
      problemAt(df, pp, "\"ports\" of composite '" + type + "' must be an object of name: \"node.port\"");
      return;
    }
    for (const auto& [name, target] : d["ports"].items()) {
      const std::string tp = pp + "/" + pointerToken(name);
      std::vector<std::pair<std::string, std::string>> targets;  // label, pointer
      if (target.is_string()) {
        targets.push_back({target.get<std::string>(), tp});
      } else if (target.is_array()) {
        for (size_t i = 0; i < target.size(); ++i) {
          if (target[i].is_string())
            targets.push_back({target[i].get<std::string>(), tp + "/" + std::to_string(i)});
          else
            problemAt(df, tp + "/" + std::to_string(i), "an exported port must be \"node.port\"");
        }
      } else {
        problemAt(df, tp, "exported port '" + name + "' must be \"node.port\" or a list of them");
        continue;
      }
      std::vector<PortBase*> ports;
      // No usable target ([5], []) is broken too: there is no inner port to take the type from.
      bool broken = targets.empty();
      if (broken && target.empty()) problemAt(df, tp, "exported port '" + name + "' names no port");
      for (const auto& [label, lp] : targets) {
        auto resolved = resolvePort(df, lp, label, inner_scope);
        broken = broken || resolved.empty();
        ports.insert(ports.end(), resolved.begin(), resolved.end());
      }
      if (broken) {
        entry.broken_exports.insert(name);
        continue;
      }
      const bool source = isSource(ports.front());
      bool mixed = false;
      for (PortBase* q : ports) mixed = mixed || isSource(q) != source;
      if (mixed) {
        problemAt(df, tp, "exported port '" + name + "' mixes out-ports and in-ports");
        continue;
      }
      if (source && ports.size() > 1) {
        problemAt(df, tp, "exported port '" + name +
                              "' names several out-ports; only in-ports can be exported together");
        continue;
      }
      entry.exports[name] = std::move(ports);
    }
  }

  // "node.port" within `scope` -> the module ports it stands for (several for an exported in-port).
  std::vector<PortBase*> resolvePort(const SourceFile& f, const std::string& pointer,
                                     const std::string& label, const Scope& scope) {
    std::string node, port;
    if (!splitPortLabel(label, node, port)) {
      problemAt(f, pointer, "'" + label + "' is not of the form \"node.port\"");
      return {};
    }
    auto it = scope.find(node);
    if (it == scope.end()) {
      // A suggestion from a scope of thousands would make a file of bad links quadratic.
      std::vector<std::string> names;
      if (scope.size() <= 1000)
        for (const auto& [n, e] : scope) names.push_back(n);
      problemAt(f, pointer, "link to a missing node '" + node + "'" + didYouMean(node, names));
      return {};
    }
    const ScopeEntry& e = it->second;
    if (e.module) {
      PortBase* pb = e.module->port(port);
      if (!pb) {
        std::vector<std::string> names;
        for (PortBase* q : e.module->ports()) names.push_back(q->name());
        problemAt(f, pointer, "node '" + node + "' (" + e.module->typeName() + ") has no port '" +
                                  port + "'" + didYouMean(port, names) + " (its ports: " +
                                  joinNames(names) + ")");
        return {};
      }
      return {pb};
    }
    if (!e.composite.empty()) {
      auto x = e.exports.find(port);
      if (e.broken_exports.count(port)) return {};
      if (x == e.exports.end()) {
        std::vector<std::string> names;
        for (const auto& [n, v] : e.exports) names.push_back(n);
        problemAt(f, pointer, "composite node '" + node + "' (" + e.composite +
                                  ") exports no port '" + port + "'" + didYouMean(port, names) +
                                  " (it exports: " + joinNames(names) + ")");
        return {};
      }
      return x->second;
    }
    return {};  // the node itself was refused; that problem is reported already
  }

  void buildLink(const SourceFile& f, const std::string& p, const Json& link, const Scope& scope) {
    if (!link.is_object() || !link.contains("from") || !link.contains("to") ||
        !link["from"].is_string() || !link["to"].is_string()) {
      problemAt(f, p, "a link must be {\"from\": \"node.port\", \"to\": \"node.port\"}");
      return;
    }
    checkKeys(f, p, {"from", "to", "comment"});
    auto from = resolvePort(f, p + "/from", link["from"], scope);
    auto to = resolvePort(f, p + "/to", link["to"], scope);
    // A refused link is one problem, not also the in-port it meant to feed.
    for (PortBase* t : to) meant_links_.insert(t);
    if (from.empty() || to.empty()) return;
    if (from.size() > 1) {
      problemAt(f, p + "/from", "'" + link["from"].get<std::string>() +
                                    "' stands for several in-ports and cannot start a link");
      return;
    }
    for (PortBase* t : to) {
      if (auto err = graph_->connect(*from.front(), *t)) problemAt(f, p, *err);
    }
  }

  void checkRequiredLinks() {
    for (const auto& m : graph_->modules()) {
      for (PortBase* port : m->ports()) {
        if (port->kind() != PortKind::DataIn || !port->spec().required ||
            !port->peers().empty() || meant_links_.count(port))
          continue;
        auto place = node_places_.find(m.get());
        const SourceFile* f = place == node_places_.end() ? nullptr : place->second.first;
        const SourcePos pos = f ? f->src.at(place->second.second) : SourcePos{};
        problem(f, pos, "node '" + m->id() + "' (" + m->typeName() + "): in-port '" + port->name() +
                            "' (" + port->type()->name + ") is not linked");
      }
    }
  }

  void checkLoop(const SourceFile& f) {
    std::vector<const Module*> loops;
    for (const auto& m : graph_->modules())
      if (m->typeName() == EpisodeLoop::info().name) loops.push_back(m.get());
    if (loops.empty() && result_.problems.empty())
      problemAt(f, f.src.value.contains("nodes") ? "/nodes" : "",
                "the graph has no EpisodeLoop node: nothing would drive the run");
    for (size_t i = 1; i < loops.size(); ++i) {
      const auto& place = node_places_.at(loops[i]);
      problemAt(*place.first, place.second,
                "node '" + loops[i]->id() + "' is a second EpisodeLoop (the first is '" +
                    loops[0]->id() + "'); a graph has exactly one");
    }
  }

  Json freeze(const Json& doc, const ParamScope& graph_params) {
    Json frozen = doc;
    if (frozen.contains("params") && frozen["params"].is_object()) {
      for (auto& [name, decl] : frozen["params"].items()) {
        auto it = graph_params.find(name);
        if (it == graph_params.end()) continue;
        if (decl.is_object())
          decl["value"] = it->second.value;
        else
          decl = it->second.value;
      }
    }
    if (!used_composites_.empty()) {
      Json& comps = frozen["composites"];
      if (!comps.is_object()) comps = Json::object();
      for (const auto& [name, def] : used_composites_) comps[name] = *def;
    }
    return frozen;
  }

  const NodeRegistry& registry_;
  const LoadOptions& options_;
  LoadResult& result_;
  std::deque<SourceFile> files_;  // stable addresses: definitions point into them
  const SourceFile* main_ = nullptr;
  std::map<std::string, const SourceFile*> libraries_;
  std::map<std::string, CompositeDef> composites_;
  std::map<std::string, const Json*> used_composites_;
  std::set<const Json*> checked_defs_;
  std::set<const PortBase*> meant_links_;
  std::map<const Module*, std::pair<const SourceFile*, std::string>> node_places_;
  std::unique_ptr<Graph> graph_;
  long instantiated_ = 0;
  bool too_many_ = false;
};

}  // namespace

LoadResult loadGraphText(const std::string& text, const std::string& label,
                         const std::filesystem::path& dir, const NodeRegistry& registry,
                         const LoadOptions& options) {
  LoadResult result;
  Loader(registry, options, result).run(text, label, dir);
  return result;
}

LoadResult loadGraphFile(const std::filesystem::path& file, const NodeRegistry& registry,
                         const LoadOptions& options) {
  std::string text;
  const std::string error = readGraphSource(file, options.limits, text);
  if (!error.empty()) {
    LoadResult r;
    r.problems.push_back({file.string(), {}, error});
    return r;
  }
  return loadGraphText(text, file.string(), file.parent_path(), registry, options);
}

}  // namespace skygraph
