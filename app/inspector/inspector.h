// The inspector: the selected node's parameters (or, with nothing selected, the graph's name,
// description and parameters) with their types, ranges, units, help and defaults in view.
// Edits are checked as typed and go through the undo stack.
//
// An edit widget is never destroyed while it handles its own event: a committed value updates
// the editors in place, and widgets that must go are hidden and deleted from the event loop.
#pragma once

#include <QHash>
#include <QPointer>
#include <QWidget>

#include "app/document/graph_document.h"

class QUndoStack;
class QFormLayout;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QToolButton;

namespace skygraph::app {

class Inspector : public QWidget {
  Q_OBJECT

 public:
  Inspector(GraphDocument* doc, QUndoStack* undo, QWidget* parent = nullptr);

  void showNode(const QString& id);  // empty: the graph
  const QString& shownNode() const { return node_; }
  // The editor of parameter `name` as shown now (tests drive it like a user), or null.
  QWidget* editor(const QString& name) const;
  // The visible error of the last refused edit, empty when none.
  QString errorText() const;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  enum class Kind { Check, Choice, Int, Real, Text };
  struct Row {
    QPointer<QWidget> editor;
    QPointer<QLabel> note;  // help and default under the editor
    Kind kind = Kind::Text;
  };

  void rebuild();
  void clearRows();
  void buildGraphRows();
  void buildNodeRows(const DocNode& n, const NodeType& type);
  QWidget* editorFor(const ParamSpec& spec, const Json& current, const QString& node, Kind& kind);
  QWidget* withNote(QWidget* editor, QLabel* note, QToolButton* menu);
  QToolButton* paramMenu(const QString& node, const ParamSpec& spec);
  // Shows `value` in the row's editor without emitting; false when the editor cannot show it
  // (a number became a "$param" reference) and the rows must be built again.
  bool showValue(Row& row, const Json& value);
  void onParamChanged(const QString& id, const QString& name);
  void onGraphParamChanged(const QString& name);
  void scheduleRebuild();
  // Checks `value` for node `node` as the loader would; an error text, or empty.
  QString check(const QString& node, const ParamSpec& spec, const Json& value) const;
  void commit(const QString& node, const QString& name, const Json& value);
  void commitGraphParam(const QString& name, const Json& value);
  void setError(const QString& text);
  QString noteText(const ParamSpec& spec, bool is_set) const;

  // Why `name` cannot be a new graph parameter, or empty.
  QString newParamNameProblem(const QString& name) const;
  void addGraphParam();
  void renameGraphParam(const QString& name);
  void removeGraphParam(const QString& name);
  void setGraphText(const char* key, const QString& text);

  GraphDocument* doc_;
  QUndoStack* undo_;
  QString node_;
  QLabel* title_ = nullptr;
  QLabel* help_ = nullptr;
  QToolButton* more_ = nullptr;  // shows the node's whole help
  QWidget* body_ = nullptr;
  QFormLayout* form_ = nullptr;
  QLabel* error_ = nullptr;
  QHash<QString, Row> rows_;
  bool rebuild_pending_ = false;
};

}  // namespace skygraph::app
