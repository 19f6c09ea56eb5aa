// The canvas of a GraphDocument. It builds its items from the document's signals only, and
// turns what the user does (drag a link, move, delete, paste) into undo commands: the document
// stays the one truth, and undo, redo, loading and other views all update the canvas the same way.
#pragma once

#include <QGraphicsScene>
#include <QHash>
#include <QPointer>
#include <QStringList>
#include <QUndoStack>
#include <vector>

#include "app/canvas/callout_item.h"
#include "app/document/graph_document.h"

class QGraphicsPathItem;

namespace skygraph::app {

class LinkItem;
class NodeItem;
class PortItem;

class GraphScene : public QGraphicsScene {
  Q_OBJECT

 public:
  GraphScene(GraphDocument* doc, QUndoStack* undo, QObject* parent = nullptr);
  ~GraphScene() override;

  GraphDocument* document() const { return doc_; }
  QUndoStack* undoStack() const { return undo_; }

  NodeItem* nodeItem(const QString& id) const { return nodes_.value(id); }
  LinkItem* linkItem(const DocLink& link) const;
  PortItem* portItem(const QString& label) const;  // "node.port"
  // The visible message of the last refused link, while it shows.
  CalloutItem* callout() const { return callout_; }

  // In document order.
  QStringList selectedNodeIds() const;
  std::vector<DocLink> selectedLinks() const;

  // A red badge with the count on each listed node, the problems in its tooltip; nodes not
  // listed lose theirs. Kept for nodes added later, until the next call.
  void setProblems(const QHash<QString, QStringList>& by_node);

  // The selected nodes and the links between them as a fragment of the graph file format:
  // {"skygraph": 1, "nodes": [...], "links": [...], "ui": {"nodes": {id: {"x", "y"}}}}.
  QString selectionToJson() const;
  // Adds a fragment's nodes with fresh ids, moved by `offset`, with the links among them, as
  // one undo step, and selects them. Returns the new ids (empty if the text is no fragment).
  QStringList pasteJson(const QString& text, const QPointF& offset);

 public slots:
  // A node of `type` with its top-left corner at `pos`, id from the type's name; returns the id.
  QString addNode(const QString& type, const QPointF& pos);
  void deleteSelection();
  void copySelection();
  void cutSelection();
  void paste();
  void duplicateSelection();
  void selectAll();

 signals:
  // A link the user drew was refused; the reason also shows beside the port for a while.
  void linkRefused(const QString& reason);
  // A double-click on empty canvas: the view answers with the quick-add palette.
  void quickAddRequested(const QPointF& scene_pos, const QPoint& screen_pos);
  void nodeDoubleClicked(const QString& id);

 protected:
  void mousePressEvent(QGraphicsSceneMouseEvent* event) override;
  void mouseMoveEvent(QGraphicsSceneMouseEvent* event) override;
  void mouseReleaseEvent(QGraphicsSceneMouseEvent* event) override;
  void mouseDoubleClickEvent(QGraphicsSceneMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void onNodeAdded(const QString& id);
  void onNodeRemoved(const QString& id);
  void onNodeMoved(const QString& id);
  void onNodeRenamed(const QString& old_id, const QString& new_id);
  void onParamChanged(const QString& id);
  void onLinkAdded(const DocLink& link);
  void onLinkRemoved(const DocLink& link);
  void rebuild();
  void syncLinks();
  void clearItems();
  void deleteLinkItem(LinkItem* item);
  PortItem* portFor(const QString& label, bool source);

  PortItem* portAt(const QPointF& scene_pos) const;
  void startLinkDrag(PortItem* port);
  void endLinkDrag();
  void finishLinkDrag(PortItem* target);
  void refuse(const QString& reason, PortItem* at);

  GraphDocument* doc_;
  QUndoStack* undo_;
  QHash<QString, NodeItem*> nodes_;
  QHash<QString, LinkItem*> links_;  // by linkKey()
  QHash<QString, QStringList> problems_;
  QPointer<CalloutItem> callout_;

  PortItem* drag_port_ = nullptr;  // where the link being drawn starts
  QGraphicsPathItem* draft_ = nullptr;
  PortItem* hover_port_ = nullptr;
  QHash<QString, QPointF> press_positions_;  // of the selected nodes, to tell a move

  QString last_paste_text_;
  int paste_count_ = 0;
};

}  // namespace skygraph::app
