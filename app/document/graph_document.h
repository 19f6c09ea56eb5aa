// The graph being edited: nodes with their parameters and canvas positions, links, graph
// parameters, and whatever else the file holds (composites, description, run settings), kept
// so that saving changes only what the user changed. No widget code: the canvas and the
// inspector are views of it, and every change goes through an undoable command (commands.h).
#pragma once

#include <QHash>
#include <QObject>
#include <QPointF>
#include <QString>
#include <map>
#include <optional>
#include <vector>

#include "engine/core/json_value.h"
#include "engine/core/registry.h"
#include "engine/file/graph_file.h"
#include "engine/file/problems.h"

namespace skygraph::app {

struct DocNode {
  QString id;
  QString type;
  Json params = Json::object();  // only the values the file sets; defaults come from the registry
  QPointF pos;
};

struct DocLink {
  QString from;  // "node.port"
  QString to;
  bool operator==(const DocLink& o) const { return from == o.from && to == o.to; }
};

class GraphDocument : public QObject {
  Q_OBJECT

 public:
  explicit GraphDocument(const NodeRegistry& registry, QObject* parent = nullptr);

  const NodeRegistry& registry() const { return registry_; }

  // The engine's graph format; layout goes to "ui" only, so headless runs ignore it.
  Json toJson() const;
  // Replaces everything. A document that the engine would refuse still opens: its problems are
  // listed by validate(), nothing is thrown away.
  void fromJson(const Json& doc);
  void clear();
  // Places every node in columns that follow the links (for files without a layout).
  void layOut();

  // Reading and writing files. Returns an error text, empty on success; a file that cannot be
  // read or parsed leaves the document as it was. save() writes atomically, keeps the order and
  // formatting of what did not change, and marks the document clean.
  QString load(const QString& path);
  // The two halves of load(): reading and parsing, which changes nothing, and taking the result.
  // A file of the wrong shape is refused with the engine loader's problems for it.
  static QString readFile(const QString& path, const NodeRegistry& registry, Json& value,
                          std::string& text);
  void adopt(const QString& path, const Json& value, std::string text);
  QString save(const QString& path);
  const QString& path() const { return path_; }

  const std::vector<DocNode>& nodes() const { return nodes_; }
  const DocNode* node(const QString& id) const;
  int nodeIndex(const QString& id) const;
  const std::vector<DocLink>& links() const { return links_; }
  const Json& graphParams() const { return params_; }
  QString name() const;
  QString description() const;

  // A node type by name: the registry's, or one made from a composite of this document (its
  // exported ports and parameters), so that the canvas and checkLink treat both alike.
  const NodeType* nodeType(const QString& type) const;
  // The definition of composite `name`, inline or from its library file; null when unknown.
  Json compositeDefinition(const QString& name) const;
  QStringList compositeNames() const;

  // Replaces the whole graph as one edit (grouping, ungrouping): keeps the path, marks dirty.
  void replace(const Json& doc);

  // An id not used yet, from a type name: "learner", "learner2", ...
  QString freshId(const QString& base) const;

  // Why from -> to may not be linked (the engine's one rule, engine/core/link_check.h), or
  // nothing. Knows node types, so it works before any module exists.
  std::optional<QString> checkLink(const QString& from, const QString& to) const;

  // Everything the engine's loader finds wrong, at once. While the graph is as read from its
  // file, each problem names that file and its line; once edited, the file and no line (the
  // lines on disk no longer hold the graph); a new graph is "untitled".
  Problems validate() const { return check().problems; }
  // The engine's load of the document as it is now: its problems, and the graph when there are
  // none (which the app's first run of an opened file takes instead of loading it again).
  LoadResult check() const;
  // A top-level key kept as the file has it ("run", "description", ...), or null.
  Json topLevel(const std::string& key) const { return rest_.value(key, Json()); }
  // What keeps a graph the engine would load from learning anything: a learner that no reward
  // reaches (its "reward" slot unlinked) or whose actions go nowhere (its "action" signal
  // unlinked). Each names the node and the port.
  Problems readiness() const;

  // Raw edits; the undo commands call these, and each emits its signal.
  void insertNode(const DocNode& n, int index = -1);
  void removeNode(const QString& id);  // the node only: its links go first, by command
  void moveNode(const QString& id, const QPointF& pos);
  void setParam(const QString& id, const QString& name, const Json& value);  // null: unset
  void renameNode(const QString& id, const QString& new_id);  // links follow
  void insertLink(const DocLink& l, int index = -1);
  void removeLink(const DocLink& l);
  void setGraphParam(const QString& name, const Json& value);  // the value, help kept
  void setInfo(const QString& key, const QString& value);      // "name" or "description"

  bool isDirty() const { return dirty_; }
  void setClean();
  void markDirty() { touch(); }

 signals:
  void nodeAdded(const QString& id);
  void nodeRemoved(const QString& id);
  void nodeMoved(const QString& id);
  void nodeRenamed(const QString& old_id, const QString& new_id);
  void paramChanged(const QString& id, const QString& name);
  void linkAdded(const skygraph::app::DocLink& link);
  void linkRemoved(const skygraph::app::DocLink& link);
  void graphParamChanged(const QString& name);
  void infoChanged();  // the graph's name or description
  void reset();    // after fromJson()/clear(): rebuild every view
  void opened();   // after adopt()/clear(): another graph, so views drop what the last one showed
  void changed();  // after any edit
  void dirtyChanged(bool dirty);

 private:
  void touch();
  void rebuildCompositeTypes();
  void invalidateIndex() { index_valid_ = false; }

  const NodeRegistry& registry_;
  std::vector<DocNode> nodes_;
  std::vector<DocLink> links_;
  Json params_ = Json::object();
  Json rest_ = Json::object();  // every other top-level key, kept as it was
  std::map<QString, NodeType> composite_types_;
  QString path_;
  // The file's text as read or last written: problems of an unchanged graph point into it, and
  // saving rewrites only what changed.
  std::string file_text_;
  bool dirty_ = false;
  // Node ids to places, rebuilt on the first look-up after an edit: a graph of 10,000 nodes
  // loads without 10,000 linear searches.
  mutable QHash<QString, int> index_;
  mutable bool index_valid_ = false;
};

}  // namespace skygraph::app

Q_DECLARE_METATYPE(skygraph::app::DocLink)
