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
  // The nodes and links, bounded: what itemsBoundingRect() gives, without the sorted list of
  // every item (ports and labels included) that it builds first, which took most of a second
  // at 10,000 nodes for each fit, minimap paint and scroll.
  QRectF contentRect() const;
  const QHash<QString, NodeItem*>& nodeItems() const { return nodes_; }

  // The selected nodes and the links between them as a fragment of the graph file format:
  // {"skygraph": 1, "nodes": [...], "links": [...], "ui": {"nodes": {id: {"x", "y"}}}}.
  QString selectionToJson() const;
  // Adds a fragment's nodes with fresh ids, moved by `offset`, with the links among them, as
  // one undo step, and selects them. Returns the new ids (empty if the text is no fragment).
  QStringList pasteJson(const QString& text, const QPointF& offset);

  // The nodes whose id, type or a parameter value contains `text` (case-insensitive), ids
  // first, then types, then parameters, each in document order.
  QStringList find(const QString& text) const;

  // The node types that have a port that could take a link drawn from `port_label` (a node
  // of that type added fresh, checked by the engine's link rule), in registry order, then the
  // document's composites; and which port of `type` that would be.
  QStringList typesAccepting(const QString& port_label) const;
  QString acceptingPort(const QString& type, const QString& port_label) const;
  // A node of `type` whose accepting port sits at `at`, linked to `port_label`: one undo step.
  // Returns the new id, empty if the type cannot take the link.
  QString addLinkedNode(const QString& type, const QString& port_label, const QPointF& at);

  // Renames a node as one undo step; returns why not, or empty.
  QString renameNode(const QString& id, const QString& new_id);
  // Removes every link of a port ("node.port") as one undo step.
  void disconnectPort(const QString& port_label);

  enum class Align { Left, Right, Top, Bottom, HorizontalCenter, VerticalCenter };
  enum class EventLinks { Show, Fade, Hide };
  void setEventLinks(EventLinks mode);
  EventLinks eventLinks() const { return event_links_; }

  // Node fonts and ports are drawn this much larger (presentation mode); positions stay.
  void setPresentationScale(double scale);
  double presentationScale() const { return presentation_scale_; }
  // Links detour around the nodes in their way only up to this many nodes: routing costs a
  // scene query per link, and a graph of 10,000 nodes must open in well under two seconds.
  static constexpr int kMaxRoutedNodes = 2000;
  bool routesAroundNodes() const { return nodes_.size() <= kMaxRoutedNodes; }
  // A node's card in scene coordinates, without its shadow and selection halo.
  QRectF nodeRect(const QString& id) const;

  // Links that leave one node and go the same way share a trunk (link_bundles.h), each kind
  // with its own; while on, this replaces the detours of the links it bundles.
  void setLinkBundling(bool on);
  bool bundlesLinks() const { return bundle_links_; }

  // Routes (and bundles) every link anew; runs by itself after edits (coalesced).
  void rerouteLinks();
  // Bundles anew once the event loop turns, repathing only the links whose bundle moved: what
  // a bundled link asks for while its node is dragged, cheap enough for every mouse move.
  void scheduleRebundle();

 public slots:
  // A node of `type` with its top-left corner at `pos`, id from the type's name; returns the id.
  QString addNode(const QString& type, const QPointF& pos);
  void deleteSelection();
  void copySelection();
  void cutSelection();
  void paste();
  void duplicateSelection();
  void selectAll();
  // Lays out the whole graph (auto_layout.h) as one undo step, keeping its top-left corner.
  void autoLayout();
  void alignSelection(Align how);
  // Equal gaps between the selected nodes, the outermost two staying where they are.
  void distributeSelection(Qt::Orientation orientation);

 signals:
  // A link the user drew was refused; the reason also shows beside the port for a while.
  void linkRefused(const QString& reason);
  // A double-click on empty canvas: the view answers with the quick-add palette.
  void quickAddRequested(const QPointF& scene_pos, const QPoint& screen_pos);
  void nodeDoubleClicked(const QString& id);
  // A link was drawn from `port_label` and let go on empty canvas: the view offers the types
  // that can take it there.
  void linkDroppedOnEmpty(const QString& port_label, const QPointF& scene_pos,
                          const QPoint& screen_pos);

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
  void finishLinkDrag(PortItem* target, const QPointF& scene_pos, const QPoint& screen_pos);
  void scheduleReroute();
  // Every link's bundle anew; `reroute_all` also routes the links whose bundle stayed.
  void bundleLinks(bool reroute_all);
  void applyLinkStyle(LinkItem* item) const;
  void pushMoves(const QHash<QString, QPointF>& to, const QString& text);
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

  EventLinks event_links_ = EventLinks::Show;
  double presentation_scale_ = 1.0;
  bool reroute_pending_ = false;
  bool rebundle_pending_ = false;
  bool bundle_links_ = false;

  QString last_paste_text_;
  int paste_count_ = 0;
};

}  // namespace skygraph::app
