#include "app/canvas/graph_scene.h"

#include <QApplication>
#include <QClipboard>
#include <QGraphicsPathItem>
#include <QGraphicsSceneMouseEvent>
#include <QKeyEvent>
#include <QSet>
#include <algorithm>

#include "app/canvas/callout_item.h"
#include "app/canvas/link_item.h"
#include "app/canvas/node_item.h"
#include "app/canvas/port_item.h"
#include "app/document/commands.h"
#include "engine/file/graph_file.h"

namespace skygraph::app {
namespace {

constexpr qreal kPasteOffset = 30;

QString linkKey(const DocLink& l) {
  return l.from + '\n' + l.to;
}

// "node.port" splits at the last dot, as the engine splits it.
bool splitLabel(const QString& label, QString& node, QString& port) {
  const int dot = label.lastIndexOf('.');
  if (dot <= 0 || dot + 1 >= label.size()) return false;
  node = label.left(dot);
  port = label.mid(dot + 1);
  return true;
}

QString nodeOf(const QString& label) {
  QString node, port;
  return splitLabel(label, node, port) ? node : QString();
}

// "learner2" pastes as "learner3", not "learner22".
QString idBase(const QString& id) {
  int end = id.size();
  while (end > 1 && id[end - 1].isDigit()) --end;
  return id.left(end);
}

}  // namespace

GraphScene::GraphScene(GraphDocument* doc, QUndoStack* undo, QObject* parent)
    : QGraphicsScene(parent), doc_(doc), undo_(undo) {
  connect(doc_, &GraphDocument::nodeAdded, this, &GraphScene::onNodeAdded);
  connect(doc_, &GraphDocument::nodeRemoved, this, &GraphScene::onNodeRemoved);
  connect(doc_, &GraphDocument::nodeMoved, this, &GraphScene::onNodeMoved);
  connect(doc_, &GraphDocument::nodeRenamed, this, &GraphScene::onNodeRenamed);
  connect(doc_, &GraphDocument::paramChanged, this, &GraphScene::onParamChanged);
  connect(doc_, &GraphDocument::linkAdded, this, &GraphScene::onLinkAdded);
  connect(doc_, &GraphDocument::linkRemoved, this, &GraphScene::onLinkRemoved);
  connect(doc_, &GraphDocument::reset, this, &GraphScene::rebuild);
  rebuild();
}

GraphScene::~GraphScene() {
  clearItems();
}

LinkItem* GraphScene::linkItem(const DocLink& link) const {
  return links_.value(linkKey(link));
}

PortItem* GraphScene::portItem(const QString& label) const {
  QString node, port;
  if (!splitLabel(label, node, port)) return nullptr;
  NodeItem* n = nodes_.value(node);
  return n ? n->port(port) : nullptr;
}

QStringList GraphScene::selectedNodeIds() const {
  QStringList ids;
  for (const DocNode& n : doc_->nodes())
    if (NodeItem* item = nodes_.value(n.id); item && item->isSelected()) ids << n.id;
  return ids;
}

std::vector<DocLink> GraphScene::selectedLinks() const {
  std::vector<DocLink> out;
  for (const DocLink& l : doc_->links())
    if (LinkItem* item = links_.value(linkKey(l)); item && item->isSelected()) out.push_back(l);
  return out;
}

void GraphScene::setProblems(const QHash<QString, QStringList>& by_node) {
  problems_ = by_node;
  for (NodeItem* n : std::as_const(nodes_)) n->setProblems(problems_.value(n->id()));
}

void GraphScene::onNodeAdded(const QString& id) {
  const DocNode* n = doc_->node(id);
  if (!n || nodes_.contains(id)) return;
  auto* item = new NodeItem(*n, doc_->nodeType(n->type));
  item->setProblems(problems_.value(id));
  addItem(item);
  nodes_.insert(id, item);
}

void GraphScene::onNodeRemoved(const QString& id) {
  NodeItem* item = nodes_.take(id);
  if (!item) return;
  // The document removes links before their node; this only guards against a document that
  // does not, since a link must never outlive its ports.
  for (PortItem* p : item->ports())
    for (LinkItem* l : std::vector<LinkItem*>(p->links())) deleteLinkItem(l);
  if (hover_port_ && hover_port_->node() == item) hover_port_ = nullptr;
  if (drag_port_ && drag_port_->node() == item) endLinkDrag();
  press_positions_.remove(id);
  delete item;
}

void GraphScene::onNodeMoved(const QString& id) {
  const DocNode* n = doc_->node(id);
  if (NodeItem* item = nodes_.value(id); item && n) item->setPos(n->pos);
}

void GraphScene::onNodeRenamed(const QString& old_id, const QString& new_id) {
  NodeItem* item = nodes_.take(old_id);
  if (!item) return;
  item->setId(new_id);
  nodes_.insert(new_id, item);
  if (problems_.contains(old_id)) problems_.insert(new_id, problems_.take(old_id));
  // The links are the same items under their new names, so that a selected link stays selected.
  auto renamed = [&](const QString& label) {
    return nodeOf(label) == old_id ? new_id + label.mid(old_id.size()) : label;
  };
  for (PortItem* p : item->ports())
    for (LinkItem* l : p->links()) {
      const DocLink now{renamed(l->link().from), renamed(l->link().to)};
      if (now == l->link()) continue;
      links_.remove(linkKey(l->link()));
      l->setLink(now);
      links_.insert(linkKey(now), l);
    }
  // Whatever the document did to the links besides, the canvas ends up showing what it holds.
  syncLinks();
}

void GraphScene::onParamChanged(const QString& id) {
  // Nothing on the node shows a parameter yet; the repaint keeps it honest once something does.
  if (NodeItem* item = nodes_.value(id)) item->update();
}

PortItem* GraphScene::portFor(const QString& label, bool source) {
  QString node, port;
  if (!splitLabel(label, node, port)) return nullptr;
  NodeItem* n = nodes_.value(node);
  if (!n) return nullptr;
  if (PortItem* p = n->port(port)) return p;
  // A link to a port the type does not have (an unknown type, a renamed port) is drawn to a
  // grey stand-in port, so that the user sees it and can delete it.
  PortItem::Info info;
  info.name = port;
  info.kind = source ? PortKind::DataOut : PortKind::DataIn;
  info.help =
      n->isKnownType() ? "The type " + n->typeName() + " has no port of this name." : QString();
  return n->addPort(std::move(info));
}

void GraphScene::onLinkAdded(const DocLink& link) {
  if (links_.contains(linkKey(link))) return;
  PortItem* from = portFor(link.from, true);
  PortItem* to = portFor(link.to, false);
  if (!from || !to) return;
  auto* item = new LinkItem(link, from, to);
  addItem(item);
  links_.insert(linkKey(link), item);
}

void GraphScene::onLinkRemoved(const DocLink& link) {
  if (LinkItem* item = links_.value(linkKey(link))) deleteLinkItem(item);
}

void GraphScene::deleteLinkItem(LinkItem* item) {
  links_.remove(linkKey(item->link()));
  delete item;
}

void GraphScene::syncLinks() {
  QSet<QString> wanted;
  for (const DocLink& l : doc_->links()) wanted.insert(linkKey(l));
  for (LinkItem* item : links_.values())
    if (!wanted.contains(linkKey(item->link()))) deleteLinkItem(item);
  for (const DocLink& l : doc_->links()) onLinkAdded(l);
}

void GraphScene::clearItems() {
  endLinkDrag();
  delete callout_;
  // Links first: they detach from their ports as they go.
  for (LinkItem* l : links_.values()) delete l;
  links_.clear();
  qDeleteAll(nodes_);
  nodes_.clear();
  hover_port_ = nullptr;
  press_positions_.clear();
}

void GraphScene::rebuild() {
  clearItems();
  for (const DocNode& n : doc_->nodes()) onNodeAdded(n.id);
  for (const DocLink& l : doc_->links()) onLinkAdded(l);
}

PortItem* GraphScene::portAt(const QPointF& scene_pos) const {
  for (QGraphicsItem* item : items(scene_pos))
    if (item->type() == PortItem::Type) return static_cast<PortItem*>(item);
  return nullptr;
}

void GraphScene::startLinkDrag(PortItem* port) {
  drag_port_ = port;
  draft_ = new QGraphicsPathItem;
  draft_->setPen(LinkItem::linkPen(port->color(), port->isEvent()));
  draft_->setZValue(50);
  addItem(draft_);
  // Ringing every port that would take the link shows where it can go before the user tries.
  for (NodeItem* n : std::as_const(nodes_))
    for (PortItem* p : n->ports()) {
      if (p == port || p->isInput() == port->isInput()) continue;
      PortItem* from = port->isInput() ? p : port;
      PortItem* to = port->isInput() ? port : p;
      const bool linked = links_.contains(linkKey({from->label(), to->label()}));
      if (!linked && !doc_->checkLink(from->label(), to->label()))
        p->setDropState(PortItem::DropState::Accepts);
    }
}

void GraphScene::endLinkDrag() {
  for (NodeItem* n : std::as_const(nodes_))
    for (PortItem* p : n->ports()) p->setDropState(PortItem::DropState::None);
  delete draft_;
  draft_ = nullptr;
  drag_port_ = nullptr;
  hover_port_ = nullptr;
}

void GraphScene::finishLinkDrag(PortItem* target) {
  PortItem* start = drag_port_;
  endLinkDrag();
  if (!target || target == start) return;  // let go on empty canvas: nothing happens
  // Drawn either way, stored source first.
  const bool forward = !start->isInput() || target->isInput();
  const DocLink link{(forward ? start : target)->label(), (forward ? target : start)->label()};
  if (links_.contains(linkKey(link))) {
    refuse("'" + link.from + "' and '" + link.to + "' are already linked", target);
    return;
  }
  if (std::optional<QString> why = doc_->checkLink(link.from, link.to)) {
    refuse(*why, target);
    return;
  }
  undo_->push(new AddLinkCommand(doc_, link));
}

void GraphScene::refuse(const QString& reason, PortItem* at) {
  delete callout_;
  callout_ = new CalloutItem(reason, at->anchor(), at->isInput());
  addItem(callout_);
  Q_EMIT linkRefused(reason);
}

void GraphScene::mousePressEvent(QGraphicsSceneMouseEvent* event) {
  if (event->button() == Qt::LeftButton && !drag_port_) {
    if (PortItem* port = portAt(event->scenePos())) {
      startLinkDrag(port);
      event->accept();
      return;
    }
  }
  QGraphicsScene::mousePressEvent(event);
  if (event->button() == Qt::LeftButton) {
    press_positions_.clear();
    for (NodeItem* n : std::as_const(nodes_))
      if (n->isSelected()) press_positions_.insert(n->id(), n->pos());
  }
}

void GraphScene::mouseMoveEvent(QGraphicsSceneMouseEvent* event) {
  if (!drag_port_) {
    QGraphicsScene::mouseMoveEvent(event);
    return;
  }
  const QPointF a = drag_port_->anchor();
  const QPointF b = event->scenePos();
  draft_->setPath(drag_port_->isInput() ? LinkItem::curve(b, a) : LinkItem::curve(a, b));
  PortItem* over = portAt(event->scenePos());
  if (over != hover_port_) {
    if (hover_port_ && hover_port_->dropState() == PortItem::DropState::Hovered)
      hover_port_->setDropState(PortItem::DropState::Accepts);
    if (over && over->dropState() == PortItem::DropState::Accepts)
      over->setDropState(PortItem::DropState::Hovered);
    hover_port_ = over;
  }
  event->accept();
}

void GraphScene::mouseReleaseEvent(QGraphicsSceneMouseEvent* event) {
  if (drag_port_) {
    if (event->button() == Qt::LeftButton) finishLinkDrag(portAt(event->scenePos()));
    event->accept();
    return;
  }
  QGraphicsScene::mouseReleaseEvent(event);
  if (event->button() != Qt::LeftButton) return;
  QStringList ids;
  std::vector<QPointF> from, to;
  for (auto it = press_positions_.cbegin(); it != press_positions_.cend(); ++it) {
    NodeItem* n = nodes_.value(it.key());
    if (!n || n->pos() == it.value()) continue;
    ids << it.key();
    from.push_back(it.value());
    to.push_back(n->pos());
  }
  press_positions_.clear();
  if (!ids.isEmpty()) undo_->push(new MoveNodesCommand(doc_, ids, from, to));
}

void GraphScene::mouseDoubleClickEvent(QGraphicsSceneMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    const QList<QGraphicsItem*> hit = items(event->scenePos());
    auto node = std::find_if(hit.begin(), hit.end(),
                             [](QGraphicsItem* i) { return i->type() == NodeItem::Type; });
    if (node != hit.end()) {
      Q_EMIT nodeDoubleClicked(static_cast<NodeItem*>(*node)->id());
      event->accept();
      return;
    }
    if (hit.isEmpty()) {
      Q_EMIT quickAddRequested(event->scenePos(), event->screenPos());
      event->accept();
      return;
    }
  }
  QGraphicsScene::mouseDoubleClickEvent(event);
}

void GraphScene::keyPressEvent(QKeyEvent* event) {
  if (focusItem()) {
    QGraphicsScene::keyPressEvent(event);
    return;
  }
  if (event->key() == Qt::Key_Escape && drag_port_) {
    endLinkDrag();
  } else if (event->matches(QKeySequence::Delete) || event->key() == Qt::Key_Backspace) {
    deleteSelection();
  } else if (event->matches(QKeySequence::Copy)) {
    copySelection();
  } else if (event->matches(QKeySequence::Cut)) {
    cutSelection();
  } else if (event->matches(QKeySequence::Paste)) {
    paste();
  } else if (event->matches(QKeySequence::SelectAll)) {
    selectAll();
  } else if (event->key() == Qt::Key_D && event->modifiers() == Qt::ControlModifier) {
    duplicateSelection();
  } else {
    QGraphicsScene::keyPressEvent(event);
    return;
  }
  event->accept();
}

QString GraphScene::addNode(const QString& type, const QPointF& pos) {
  DocNode n;
  n.id = doc_->freshId(type.toLower());
  n.type = type;
  n.pos = pos;
  undo_->push(new AddItemsCommand(doc_, {n}, {}, tr("Add %1").arg(n.id)));
  clearSelection();
  if (NodeItem* item = nodes_.value(n.id)) item->setSelected(true);
  return n.id;
}

void GraphScene::deleteSelection() {
  const QStringList ids = selectedNodeIds();
  std::vector<DocLink> links;
  // Links of a deleted node go with it; naming them again would remove them twice.
  for (const DocLink& l : selectedLinks())
    if (!ids.contains(nodeOf(l.from)) && !ids.contains(nodeOf(l.to))) links.push_back(l);
  if (ids.isEmpty() && links.empty()) return;
  undo_->push(new RemoveItemsCommand(doc_, ids, links));
}

QString GraphScene::selectionToJson() const {
  const QStringList ids = selectedNodeIds();
  Json nodes = Json::array();
  Json layout = Json::object();
  for (const QString& id : ids) {
    const DocNode* n = doc_->node(id);
    Json jn = {{"id", n->id.toStdString()}, {"type", n->type.toStdString()}};
    if (!n->params.empty()) jn["params"] = n->params;
    nodes.push_back(std::move(jn));
    layout[n->id.toStdString()] = {{"x", n->pos.x()}, {"y", n->pos.y()}};
  }
  Json links = Json::array();
  for (const DocLink& l : doc_->links())
    if (ids.contains(nodeOf(l.from)) && ids.contains(nodeOf(l.to)))
      links.push_back({{"from", l.from.toStdString()}, {"to", l.to.toStdString()}});
  const Json fragment = {{"skygraph", kGraphFormatVersion},
                         {"nodes", std::move(nodes)},
                         {"links", std::move(links)},
                         {"ui", {{"nodes", std::move(layout)}}}};
  return QString::fromStdString(fragment.dump(2));
}

QStringList GraphScene::pasteJson(const QString& text, const QPointF& offset) {
  const Json j = Json::parse(text.toStdString(), nullptr, false);
  if (!j.is_object() || !j.contains("nodes") || !j["nodes"].is_array()) return {};
  Json layout = Json::object();
  if (j.contains("ui") && j["ui"].is_object() && j["ui"].contains("nodes") &&
      j["ui"]["nodes"].is_object())
    layout = j["ui"]["nodes"];

  QHash<QString, QString> new_ids;
  QSet<QString> taken;
  std::vector<DocNode> nodes;
  for (const Json& jn : j["nodes"]) {
    if (!jn.is_object() || !jn.contains("id") || !jn["id"].is_string() || !jn.contains("type") ||
        !jn["type"].is_string())
      continue;
    DocNode n;
    const QString old_id = QString::fromStdString(jn["id"].get<std::string>());
    const QString base = idBase(old_id);
    // freshId knows the document; `taken` knows this paste, which is not in it yet.
    n.id = doc_->freshId(base);
    for (int i = 2; taken.contains(n.id); ++i) n.id = doc_->freshId(base + QString::number(i));
    taken.insert(n.id);
    new_ids.insert(old_id, n.id);
    n.type = QString::fromStdString(jn["type"].get<std::string>());
    if (jn.contains("params") && jn["params"].is_object()) n.params = jn["params"];
    const Json& at = layout.contains(old_id.toStdString()) ? layout[old_id.toStdString()] : Json();
    if (at.is_object() && at.value("x", Json()).is_number() && at.value("y", Json()).is_number())
      n.pos = QPointF(at["x"].get<double>(), at["y"].get<double>());
    n.pos += offset;
    nodes.push_back(std::move(n));
  }
  if (nodes.empty()) return {};

  std::vector<DocLink> links;
  if (j.contains("links") && j["links"].is_array())
    for (const Json& jl : j["links"]) {
      if (!jl.is_object() || !jl.value("from", Json()).is_string() ||
          !jl.value("to", Json()).is_string())
        continue;
      QString from_node, from_port, to_node, to_port;
      if (!splitLabel(QString::fromStdString(jl["from"].get<std::string>()), from_node,
                      from_port) ||
          !splitLabel(QString::fromStdString(jl["to"].get<std::string>()), to_node, to_port) ||
          !new_ids.contains(from_node) || !new_ids.contains(to_node))
        continue;
      links.push_back({new_ids[from_node] + '.' + from_port, new_ids[to_node] + '.' + to_port});
    }

  QStringList ids;
  for (const DocNode& n : nodes) ids << n.id;
  undo_->push(new AddItemsCommand(
      doc_, std::move(nodes), std::move(links),
      ids.size() == 1 ? tr("Paste %1").arg(ids.front()) : tr("Paste %1 nodes").arg(ids.size())));
  clearSelection();
  for (const QString& id : ids)
    if (NodeItem* item = nodes_.value(id)) item->setSelected(true);
  return ids;
}

void GraphScene::copySelection() {
  if (selectedNodeIds().isEmpty()) return;
  const QString text = selectionToJson();
  QApplication::clipboard()->setText(text);
  last_paste_text_ = text;
  paste_count_ = 0;
}

void GraphScene::cutSelection() {
  copySelection();
  deleteSelection();
}

void GraphScene::paste() {
  const QString text = QApplication::clipboard()->text();
  // Pasting the same thing again steps further, so that copies do not pile up on one spot.
  if (text != last_paste_text_) {
    last_paste_text_ = text;
    paste_count_ = 0;
  }
  ++paste_count_;
  pasteJson(text, QPointF(kPasteOffset, kPasteOffset) * paste_count_);
}

void GraphScene::duplicateSelection() {
  if (selectedNodeIds().isEmpty()) return;
  pasteJson(selectionToJson(), QPointF(kPasteOffset, kPasteOffset));
}

void GraphScene::selectAll() {
  for (NodeItem* n : std::as_const(nodes_)) n->setSelected(true);
  for (LinkItem* l : std::as_const(links_)) l->setSelected(true);
}

}  // namespace skygraph::app
