// Every edit of a GraphDocument as an undoable command. undo() makes the same document calls,
// in reverse, as redo() did, so views hear the same signals either way.
#pragma once

#include <QUndoCommand>
#include <vector>

#include "app/document/graph_document.h"

namespace skygraph::app {

// Adds nodes and links together (a new node, a paste, a duplicate).
class AddItemsCommand : public QUndoCommand {
 public:
  AddItemsCommand(GraphDocument* doc, std::vector<DocNode> nodes, std::vector<DocLink> links,
                  const QString& text);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  std::vector<DocNode> nodes_;
  std::vector<DocLink> links_;
};

// Removes nodes with every link that touches them, and the given links.
class RemoveItemsCommand : public QUndoCommand {
 public:
  RemoveItemsCommand(GraphDocument* doc, const QStringList& node_ids,
                     const std::vector<DocLink>& links);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  std::vector<std::pair<int, DocNode>> nodes_;  // with their places in the document
  std::vector<std::pair<int, DocLink>> links_;
};

// Consecutive moves of the same nodes merge into one step.
class MoveNodesCommand : public QUndoCommand {
 public:
  MoveNodesCommand(GraphDocument* doc, QStringList ids, std::vector<QPointF> from,
                   std::vector<QPointF> to);
  void redo() override;
  void undo() override;
  int id() const override { return 1; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  GraphDocument* doc_;
  QStringList ids_;
  std::vector<QPointF> from_, to_;
};

class AddLinkCommand : public QUndoCommand {
 public:
  AddLinkCommand(GraphDocument* doc, DocLink link);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  DocLink link_;
};

// A node parameter; a null value unsets it (back to the type's default).
class SetParamCommand : public QUndoCommand {
 public:
  SetParamCommand(GraphDocument* doc, QString id, QString name, Json value);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  QString id_, name_;
  Json old_, new_;
};

class SetGraphParamCommand : public QUndoCommand {
 public:
  SetGraphParamCommand(GraphDocument* doc, QString name, Json value);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  QString name_;
  Json old_, new_;
};

// The graph's name or description.
class SetInfoCommand : public QUndoCommand {
 public:
  SetInfoCommand(GraphDocument* doc, QString key, QString value);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  QString key_, old_, new_;
};

// The whole graph before and after an edit that reshapes it (group, ungroup).
class ReplaceDocumentCommand : public QUndoCommand {
 public:
  ReplaceDocumentCommand(GraphDocument* doc, Json before, Json after, const QString& text);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  Json before_, after_;
};

class RenameNodeCommand : public QUndoCommand {
 public:
  RenameNodeCommand(GraphDocument* doc, QString old_id, QString new_id);
  void redo() override;
  void undo() override;

 private:
  GraphDocument* doc_;
  QString old_, new_;
};

}  // namespace skygraph::app
