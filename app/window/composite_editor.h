// Opens a composite of the document to edit inside: its nodes, links and parameters on a canvas
// of their own, with their own undo history. Going back writes the definition into the graph as
// one undoable edit of the graph; cancelling leaves the graph as it was.
#pragma once

#include <QDialog>

#include "app/document/graph_document.h"

class QUndoStack;
class QListWidget;

namespace skygraph::app {

class GraphScene;
class GraphView;
class Inspector;

class CompositeEditor : public QDialog {
  Q_OBJECT

 public:
  // `name` must be an inline composite of `graph` (library composites are edited in their file).
  CompositeEditor(GraphDocument* graph, QUndoStack* graph_undo, const QString& name,
                  QWidget* parent = nullptr);

  GraphDocument* document() const { return doc_; }
  QUndoStack* undoStack() const { return undo_; }
  // Writes the edited definition back (one undo step of the graph, none if nothing changed).
  void apply();
  // The graph as it would be with the edited definition in place.
  Json graphWithEdits() const;

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  void refreshProblems();

  GraphDocument* graph_;
  QUndoStack* graph_undo_;
  QString name_;
  Json definition_;  // as opened
  GraphDocument* doc_;
  QUndoStack* undo_;
  GraphScene* scene_;
  GraphView* view_;
  Inspector* inspector_;
  QListWidget* problems_;
};

}  // namespace skygraph::app
