#include "app/document/graph_document.h"

#include <QFileInfo>

#include "app/document/graph_shape.h"
#include "app/document/preserving_json.h"
#include "engine/core/graph.h"
#include "engine/core/link_check.h"
#include "engine/file/graph_file.h"
#include "engine/run/atomic_file.h"

namespace skygraph::app {

GraphDocument::GraphDocument(const NodeRegistry& registry, QObject* parent)
    : QObject(parent), registry_(registry) {}

namespace {

std::string str(const QString& s) { return s.toStdString(); }
QString qstr(const std::string& s) { return QString::fromStdString(s); }

}  // namespace

Json GraphDocument::toJson() const {
  Json doc = rest_;
  doc["skygraph"] = kGraphFormatVersion;
  if (!params_.empty()) doc["params"] = params_;
  Json nodes = Json::array();
  Json layout = Json::object();
  for (const DocNode& n : nodes_) {
    Json j = {{"id", str(n.id)}, {"type", str(n.type)}};
    if (!n.params.empty()) j["params"] = n.params;
    nodes.push_back(std::move(j));
    layout[str(n.id)] = {{"x", n.pos.x()}, {"y", n.pos.y()}};
  }
  doc["nodes"] = std::move(nodes);
  Json links = Json::array();
  for (const DocLink& l : links_) links.push_back({{"from", str(l.from)}, {"to", str(l.to)}});
  doc["links"] = std::move(links);
  Json ui = doc.contains("ui") && doc["ui"].is_object() ? doc["ui"] : Json::object();
  ui["nodes"] = std::move(layout);
  doc["ui"] = std::move(ui);
  return doc;
}

void GraphDocument::fromJson(const Json& doc) {
  nodes_.clear();
  links_.clear();
  params_ = Json::object();
  rest_ = Json::object();
  if (doc.is_object()) {
    for (const auto& [key, value] : doc.items())
      if (key != "nodes" && key != "links" && key != "params" && key != "skygraph") rest_[key] = value;
    if (doc.contains("params") && doc["params"].is_object()) params_ = doc["params"];
    const Json* layout = nullptr;
    if (doc.contains("ui") && doc["ui"].is_object() && doc["ui"].contains("nodes") &&
        doc["ui"]["nodes"].is_object())
      layout = &doc["ui"]["nodes"];
    int i = 0;
    if (doc.contains("nodes") && doc["nodes"].is_array()) {
      for (const Json& n : doc["nodes"]) {
        if (!n.is_object()) continue;
        DocNode d;
        d.id = qstr(n.value("id", std::string()));
        d.type = qstr(n.value("type", std::string()));
        if (n.contains("params") && n["params"].is_object()) d.params = n["params"];
        // Files written by hand have no layout: lay them out in rows until the user moves them.
        d.pos = QPointF(260.0 * (i % 4), 180.0 * (i / 4));
        if (layout && layout->contains(str(d.id))) {
          const Json& p = (*layout)[str(d.id)];
          if (p.is_object() && p.contains("x") && p.contains("y") && p["x"].is_number() &&
              p["y"].is_number())
            d.pos = QPointF(p["x"].get<double>(), p["y"].get<double>());
        }
        nodes_.push_back(std::move(d));
        ++i;
      }
    }
    if (doc.contains("links") && doc["links"].is_array())
      for (const Json& l : doc["links"])
        if (l.is_object() && l.contains("from") && l.contains("to") && l["from"].is_string() &&
            l["to"].is_string())
          links_.push_back({qstr(l["from"]), qstr(l["to"])});
    if (!layout) layOut();
  }
  invalidateIndex();
  rebuildCompositeTypes();
  dirty_ = false;
  Q_EMIT reset();
  Q_EMIT dirtyChanged(false);
}

void GraphDocument::replace(const Json& doc) {
  const QString path = path_;
  std::string text;
  text.swap(file_text_);  // the views rebuilt on reset() must not see the file's problems
  fromJson(doc);
  path_ = path;
  file_text_ = text;
  touch();
}

QStringList GraphDocument::compositeNames() const {
  QStringList names;
  if (rest_.contains("composites") && rest_["composites"].is_object())
    for (const auto& [name, def] : rest_["composites"].items()) names << qstr(name);
  return names;
}

Json GraphDocument::compositeDefinition(const QString& name) const {
  if (!rest_.contains("composites") || !rest_["composites"].is_object()) return nullptr;
  const std::string key = str(name);
  if (!rest_["composites"].contains(key)) return nullptr;
  const Json& def = rest_["composites"][key];
  if (def.is_object()) return def;
  if (!def.is_string()) return nullptr;
  // A library file, relative to this graph's folder.
  const QString dir = path_.isEmpty() ? QString(".") : QFileInfo(path_).absolutePath();
  std::string text;
  if (!readGraphSource(str(dir + "/" + qstr(def.get<std::string>())), JsonLimits{}, text).empty())
    return nullptr;
  const Json lib = Json::parse(text, nullptr, false);
  if (lib.is_discarded() || !lib.contains("composites") || !lib["composites"].contains(key))
    return nullptr;
  const Json& found = lib["composites"][key];
  // A library's definition is read as the graph's own are: of the shape the tools expect.
  return checkCompositeShape(found) ? Json(nullptr) : found;
}

void GraphDocument::rebuildCompositeTypes() {
  composite_types_.clear();
  // Exported ports take the spec of the inner port they stand for; nested composites resolve
  // in a few rounds (a composite that includes itself just stays unresolved, as the loader says).
  const QStringList names = compositeNames();
  for (int round = 0; round < 4; ++round) {
    for (const QString& name : names) {
      const Json def = compositeDefinition(name);
      if (!def.is_object()) continue;
      NodeType t;
      t.info = {str(name), "composite", def.value("description", std::string("A composite module."))};
      std::map<std::string, std::string> inner_types;
      for (const Json& n : def.value("nodes", Json::array()))
        inner_types[n.value("id", "")] = n.value("type", "");
      const Json def_ports = def.value("ports", Json::object());
      for (const auto& [port, target] : def_ports.items()) {
        const std::string first = target.is_array() && !target.empty() ? target[0].get<std::string>()
                                  : target.is_string()                 ? target.get<std::string>()
                                                                       : std::string();
        std::string node, inner_port;
        if (!splitPortLabel(first, node, inner_port)) continue;
        const NodeType* inner = nodeType(qstr(inner_types[node]));
        const PortSpec* spec = inner ? inner->port(inner_port) : nullptr;
        if (!spec) continue;
        PortSpec exported = *spec;
        exported.name = port;
        t.ports.push_back(exported);
      }
      const Json def_params = def.value("params", Json::object());
      for (const auto& [param, decl] : def_params.items()) {
        ParamSpec p;
        p.name = param;
        p.default_value = decl.is_object() ? decl.value("value", Json()) : decl;
        p.type = p.default_value.is_boolean()           ? typeOf<bool>()
                 : p.default_value.is_number_integer()  ? typeOf<int>()
                 : p.default_value.is_number()          ? typeOf<double>()
                 : p.default_value.is_string()          ? typeOf<std::string>()
                                                        : typeOf<std::vector<double>>();
        p.help = decl.is_object() ? decl.value("help", std::string("A composite parameter."))
                                  : std::string("A composite parameter.");
        t.params.push_back(p);
      }
      composite_types_[name] = std::move(t);
    }
  }
}

const NodeType* GraphDocument::nodeType(const QString& type) const {
  if (const NodeType* t = registry_.find(str(type))) return t;
  auto it = composite_types_.find(type);
  return it == composite_types_.end() ? nullptr : &it->second;
}

void GraphDocument::layOut() {
  // Columns by the longest chain of links leading to each node, so that data and events flow
  // left to right; a cycle just stops deepening after as many rounds as there are nodes.
  QHash<QString, int> column;
  for (const DocNode& n : nodes_) column[n.id] = 0;
  for (size_t round = 0; round < nodes_.size(); ++round) {
    bool moved = false;
    for (const DocLink& l : links_) {
      const QString a = l.from.section('.', 0, 0), b = l.to.section('.', 0, 0);
      if (a == b || !column.contains(a) || !column.contains(b)) continue;
      if (column[b] < column[a] + 1 && column[a] + 1 < static_cast<int>(nodes_.size())) {
        column[b] = column[a] + 1;
        moved = true;
      }
    }
    if (!moved) break;
  }
  QHash<int, int> rows;
  for (DocNode& n : nodes_) {
    const int c = column[n.id];
    n.pos = QPointF(280.0 * c, 200.0 * rows[c]++);
  }
}

void GraphDocument::clear() {
  path_.clear();
  file_text_.clear();
  Q_EMIT opened();
  fromJson(Json{{"skygraph", kGraphFormatVersion}, {"name", "untitled"}});
}

QString GraphDocument::readFile(const QString& path, const NodeRegistry& registry, Json& value,
                                std::string& text) {
  const std::string err = readGraphSource(str(path), JsonLimits{}, text);
  if (!err.empty()) return qstr(err);
  JsonSource src;
  JsonError jerr;
  if (!parseJsonSource(text, JsonLimits{}, src, jerr))
    return QString("%1:%2:%3: malformed JSON: %4")
        .arg(path)
        .arg(jerr.pos.line)
        .arg(jerr.pos.column)
        .arg(qstr(jerr.message));
  if (const auto bad = checkGraphShape(src.value)) {
    // Refused in the engine loader's words for that place, which `skygraph-run validate` prints
    // for the same file; in the shape check's own where the loader has none (a help text that is
    // a number).
    const SourcePos at = src.at(bad->pointer);
    const std::string dir = QFileInfo(path).absolutePath().toStdString();
    Problems same_place;
    for (const Problem& p : loadGraphText(text, str(path), dir, registry).problems)
      if (at.line > 0 && p.pos.line == at.line) same_place.push_back(p);
    if (!same_place.empty()) return qstr(formatProblems(same_place)).trimmed();
    return at.line > 0 ? QString("%1:%2:%3: %4")
                             .arg(path)
                             .arg(at.line)
                             .arg(at.column)
                             .arg(qstr(bad->message))
                       : QString("%1: %2").arg(path, qstr(bad->message));
  }
  value = std::move(src.value);
  return {};
}

void GraphDocument::adopt(const QString& path, const Json& value, std::string text) {
  // The path first: the views rebuilt on reset() ask for the problems, which name the file.
  path_ = path;
  file_text_ = std::move(text);
  Q_EMIT opened();
  fromJson(value);
}

QString GraphDocument::load(const QString& path) {
  Json value;
  std::string text;
  if (QString err = readFile(path, registry_, value, text); !err.isEmpty()) return err;
  adopt(path, value, std::move(text));
  return {};
}

QString GraphDocument::save(const QString& path) {
  const Json now = toJson();
  const std::string text = file_text_.empty() || path != path_ ? dumpGraphOrdered(now) + "\n"
                                                               : rewritePreserving(file_text_, now);
  const std::string e = writeFileAtomically(str(path), text);
  if (!e.empty()) return qstr(e);
  path_ = path;
  file_text_ = text;
  setClean();
  return {};
}

const DocNode* GraphDocument::node(const QString& id) const {
  const int i = nodeIndex(id);
  return i < 0 ? nullptr : &nodes_[static_cast<size_t>(i)];
}

int GraphDocument::nodeIndex(const QString& id) const {
  if (!index_valid_) {
    index_.clear();
    index_.reserve(static_cast<qsizetype>(nodes_.size()));
    for (size_t i = 0; i < nodes_.size(); ++i) index_.insert(nodes_[i].id, static_cast<int>(i));
    index_valid_ = true;
  }
  return index_.value(id, -1);
}

QString GraphDocument::name() const { return qstr(rest_.value("name", std::string())); }
QString GraphDocument::description() const {
  return qstr(rest_.value("description", std::string()));
}

QString GraphDocument::freshId(const QString& base) const {
  QString clean;
  for (QChar c : base)
    if (c.isLetterOrNumber() || c == '_' || c == '-') clean += c;
  if (clean.isEmpty()) clean = "node";
  if (!node(clean)) return clean;
  for (int i = 2;; ++i)
    if (!node(clean + QString::number(i))) return clean + QString::number(i);
}

std::optional<QString> GraphDocument::checkLink(const QString& from, const QString& to) const {
  std::string fn, fp, tn, tp;
  if (!splitPortLabel(str(from), fn, fp) || !splitPortLabel(str(to), tn, tp))
    return QString("a port is named \"node.port\"");
  const DocNode* a = node(qstr(fn));
  const DocNode* b = node(qstr(tn));
  if (!a || !b) return QString("no such node");
  const NodeType* ta = nodeType(a->type);
  const NodeType* tb = nodeType(b->type);
  if (!ta || !tb) return QString("unknown node type");
  const PortSpec* pa = ta->port(fp);
  const PortSpec* pb = tb->port(tp);
  if (!pa) return QString("'%1' has no port '%2'").arg(a->id, qstr(fp));
  if (!pb) return QString("'%1' has no port '%2'").arg(b->id, qstr(tp));
  int existing = 0;
  for (const DocLink& l : links_) {
    if (l.from == from && l.to == to) return QString("'%1' and '%2' are linked already").arg(from, to);
    existing += l.to == to;
  }
  if (auto e = skygraph::checkLink({str(from), pa, 0}, {str(to), pb, existing})) return qstr(*e);
  return std::nullopt;
}

LoadResult GraphDocument::check() const {
  const std::string dir = path_.isEmpty() ? std::string(".") : str(QFileInfo(path_).absolutePath());
  if (!path_.isEmpty() && !dirty_ && !file_text_.empty())
    return loadGraphText(file_text_, str(path_), dir, registry_);
  const QString label = path_.isEmpty() ? QString("untitled") : path_;
  LoadResult r = loadGraphText(toJson().dump(2), str(label), dir, registry_);
  for (Problem& p : r.problems)
    p.pos = {};  // lines of our own serialization mean nothing to the user
  return r;
}

Problems GraphDocument::readiness() const {
  Problems out;
  const std::string file = path_.isEmpty() ? std::string("untitled") : str(path_);
  auto linked = [&](const QString& label, bool as_source) {
    for (const DocLink& l : links_)
      if ((as_source ? l.from : l.to) == label) return true;
    return false;
  };
  // LS fusion's template behaviors (`<space>_learner` for each space of an LSFusion node) never
  // run: the behaviors generated from them are linked while the graph runs.
  QStringList templates;
  for (const DocNode& n : nodes_)
    if (n.type == "LSFusion" && n.params.contains("spaces") && n.params["spaces"].is_string())
      for (const QString& s : QString::fromStdString(n.params["spaces"].get<std::string>())
                                  .split(',', Qt::SkipEmptyParts))
        templates << s.trimmed() + "_";
  auto isTemplate = [&](const QString& id) {
    for (const QString& prefix : templates)
      if (id.startsWith(prefix)) return true;
    return false;
  };
  for (const DocNode& n : nodes_) {
    const NodeType* t = nodeType(n.type);
    if (!t || isTemplate(n.id)) continue;
    // A learner, by its ports: it takes rewards and sends actions (the EpisodeLoop takes rewards
    // only, to sum the return).
    const PortSpec* reward = t->port("reward");
    const PortSpec* action = t->port("action");
    if (!reward || reward->kind != PortKind::EventIn || !action ||
        action->kind != PortKind::EventOut)
      continue;
    if (!linked(n.id + ".reward", false))
      out.push_back({file,
                     {},
                     "not ready: node '" + str(n.id) + "' (" + str(n.type) +
                         "): slot 'reward' is not linked, so no reward reaches this learner"});
    const PortSpec* wire = t->port("continuous_action");
    if (!linked(n.id + ".action", true) && !(wire && linked(n.id + ".continuous_action", true)))
      out.push_back({file,
                     {},
                     "not ready: node '" + str(n.id) + "' (" + str(n.type) +
                         "): signal 'action' is not linked, so its actions reach nothing"});
  }
  return out;
}

void GraphDocument::touch() {
  const bool was = dirty_;
  dirty_ = true;
  Q_EMIT changed();
  if (!was) Q_EMIT dirtyChanged(true);
}

void GraphDocument::setClean() {
  if (!dirty_) return;
  dirty_ = false;
  Q_EMIT dirtyChanged(false);
}

void GraphDocument::insertNode(const DocNode& n, int index) {
  if (index < 0 || index > static_cast<int>(nodes_.size())) index = static_cast<int>(nodes_.size());
  nodes_.insert(nodes_.begin() + index, n);
  invalidateIndex();
  Q_EMIT nodeAdded(n.id);
  touch();
}

void GraphDocument::removeNode(const QString& id) {
  const int i = nodeIndex(id);
  if (i < 0) return;
  nodes_.erase(nodes_.begin() + i);
  invalidateIndex();
  Q_EMIT nodeRemoved(id);
  touch();
}

void GraphDocument::moveNode(const QString& id, const QPointF& pos) {
  const int i = nodeIndex(id);
  if (i < 0) return;
  nodes_[static_cast<size_t>(i)].pos = pos;
  Q_EMIT nodeMoved(id);
  touch();
}

void GraphDocument::setParam(const QString& id, const QString& name, const Json& value) {
  const int i = nodeIndex(id);
  if (i < 0) return;
  Json& p = nodes_[static_cast<size_t>(i)].params;
  if (value.is_null())
    p.erase(str(name));
  else
    p[str(name)] = value;
  Q_EMIT paramChanged(id, name);
  touch();
}

void GraphDocument::renameNode(const QString& id, const QString& new_id) {
  const int i = nodeIndex(id);
  if (i < 0 || node(new_id)) return;
  nodes_[static_cast<size_t>(i)].id = new_id;
  invalidateIndex();
  auto fix = [&](QString& label) {
    if (label.startsWith(id + ".")) label = new_id + label.mid(id.size());
  };
  for (DocLink& l : links_) {
    fix(l.from);
    fix(l.to);
  }
  Q_EMIT nodeRenamed(id, new_id);
  touch();
}

void GraphDocument::insertLink(const DocLink& l, int index) {
  if (index < 0 || index > static_cast<int>(links_.size())) index = static_cast<int>(links_.size());
  links_.insert(links_.begin() + index, l);
  Q_EMIT linkAdded(l);
  touch();
}

void GraphDocument::removeLink(const DocLink& l) {
  auto it = std::find(links_.begin(), links_.end(), l);
  if (it == links_.end()) return;
  links_.erase(it);
  Q_EMIT linkRemoved(l);
  touch();
}

void GraphDocument::setGraphParam(const QString& name, const Json& value) {
  Json& decl = params_[str(name)];
  if (decl.is_object())
    decl["value"] = value;
  else
    decl = value;
  Q_EMIT graphParamChanged(name);
  touch();
}

void GraphDocument::setInfo(const QString& key, const QString& value) {
  rest_[str(key)] = str(value);
  Q_EMIT infoChanged();
  touch();
}

}  // namespace skygraph::app
