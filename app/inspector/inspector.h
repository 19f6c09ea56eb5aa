// The inspector: the selected node's parameters (or, with nothing selected, the graph's) with
// their types, ranges, units and help. Edits are checked as typed and go through the undo stack.
#pragma once

#include <QWidget>

#include "app/document/graph_document.h"

class QUndoStack;
class QFormLayout;
class QLabel;

namespace skygraph::app {

class Inspector : public QWidget {
  Q_OBJECT

 public:
  Inspector(GraphDocument* doc, QUndoStack* undo, QWidget* parent = nullptr);

  void showNode(const QString& id);  // empty: the graph parameters
  const QString& shownNode() const { return node_; }

 private:
  void rebuild();
  QWidget* editorFor(const ParamSpec& spec, const Json& current, bool is_set);
  // Checks `value` against the spec as the loader would; an error text, or empty.
  QString check(const ParamSpec& spec, const Json& value) const;
  void commit(const QString& name, const Json& value);

  GraphDocument* doc_;
  QUndoStack* undo_;
  QString node_;
  QLabel* title_ = nullptr;
  QLabel* help_ = nullptr;
  QFormLayout* form_ = nullptr;
  QLabel* error_ = nullptr;
  bool rebuilding_ = false;
};

}  // namespace skygraph::app
