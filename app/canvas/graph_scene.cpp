#include "app/canvas/graph_scene.h"

#include <QApplication>
#include <QClipboard>
#include <QGraphicsPathItem>
#include <QGraphicsSceneMouseEvent>
#include <QKeyEvent>
#include <QRegularExpression>
#include <QSet>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <limits>

#include "app/canvas/auto_layout.h"
#include "app/canvas/callout_item.h"
#include "app/canvas/link_item.h"
#include "app/canvas/node_item.h"
#include "app/canvas/port_item.h"
#include "app/document/commands.h"
#include "engine/core/link_check.h"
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

QRectF GraphScene::contentRect() const {
  QRectF r;
  for (const NodeItem* n : std::as_const(nodes_)) r |= n->sceneBoundingRect();
  for (const LinkItem* l : std::as_const(links_))
    if (l->isVisible()) r |= l->sceneBoundingRect();
  if (callout_) r |= callout_->sceneBoundingRect();
  return r;
}

void GraphScene::onNodeAdded(const QString& id) {
  const DocNode* n = doc_->node(id);
  if (!n || nodes_.contains(id)) return;
  auto* item = new NodeItem(*n, doc_->nodeType(n->type));
  item->setProblems(problems_.value(id));
  item->setScale(presentation_scale_);
  addItem(item);
  nodes_.insert(id, item);
  scheduleReroute();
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
  scheduleReroute();
}

void GraphScene::onNodeMoved(const QString& id) {
  const DocNode* n = doc_->node(id);
  if (NodeItem* item = nodes_.value(id); item && n) item->setPos(n->pos);
  scheduleReroute();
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
  applyLinkStyle(item);
  addItem(item);
  links_.insert(linkKey(link), item);
  scheduleReroute();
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
  hover_port_ = nullptr;
  press_positions_.clear();
  // Deleting a selected item announces a selection change, and whoever hears it asks for the
  // selection: the maps must already be empty then, or they would hand out deleted items.
  QHash<QString, LinkItem*> links;
  QHash<QString, NodeItem*> nodes;
  links.swap(links_);
  nodes.swap(nodes_);
  // Links first: they detach from their ports as they go.
  qDeleteAll(links);
  qDeleteAll(nodes);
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

void GraphScene::finishLinkDrag(PortItem* target, const QPointF& scene_pos,
                                const QPoint& screen_pos) {
  PortItem* start = drag_port_;
  endLinkDrag();
  if (!target) {
    // On empty canvas the user means "a new node here, linked"; on a node, a miss.
    const QList<QGraphicsItem*> hit = items(scene_pos);
    const bool on_node = std::any_of(hit.begin(), hit.end(), [](QGraphicsItem* i) {
      return i->type() == NodeItem::Type || i->type() == PortItem::Type;
    });
    if (!on_node) Q_EMIT linkDroppedOnEmpty(start->label(), scene_pos, screen_pos);
    return;
  }
  if (target == start) return;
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
    if (event->button() == Qt::LeftButton)
      finishLinkDrag(portAt(event->scenePos()), event->scenePos(), event->screenPos());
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
  scheduleReroute();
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
  for (LinkItem* l : std::as_const(links_))
    if (l->isVisible()) l->setSelected(true);
}


QStringList GraphScene::find(const QString& text) const {
  const QString needle = text.trimmed();
  if (needle.isEmpty()) return {};
  QStringList by_id, by_type, by_param;
  for (const DocNode& n : doc_->nodes()) {
    if (n.id.contains(needle, Qt::CaseInsensitive)) {
      by_id << n.id;
      continue;
    }
    if (n.type.contains(needle, Qt::CaseInsensitive)) {
      by_type << n.id;
      continue;
    }
    if (!n.params.is_object()) continue;
    for (auto it = n.params.begin(); it != n.params.end(); ++it) {
      // Strings without their quotes, so that "maze" finds "maze.json".
      const QString value = QString::fromStdString(
          it->is_string() ? it->get<std::string>() : it->dump());
      if (value.contains(needle, Qt::CaseInsensitive)) {
        by_param << n.id;
        break;
      }
    }
  }
  return by_id + by_type + by_param;
}

namespace {

// How well a port of a new node fits the link: its own name, then its own value type, then
// anything the rule accepts (a trigger slot takes every signal).
int fitRank(const PortSpec& candidate, const PortSpec& dragged) {
  if (candidate.name == dragged.name) return 0;
  if (candidate.type == dragged.type) return 1;
  return 2;
}

}  // namespace

QString GraphScene::acceptingPort(const QString& type, const QString& port_label) const {
  QString node_id, port_name;
  if (!splitLabel(port_label, node_id, port_name)) return {};
  const DocNode* n = doc_->node(node_id);
  const NodeType* own = n ? doc_->nodeType(n->type) : nullptr;
  const PortSpec* dragged = own ? own->port(port_name.toStdString()) : nullptr;
  const NodeType* t = doc_->nodeType(type);
  if (!dragged || !t) return {};
  const bool dragged_is_source =
      dragged->kind == PortKind::DataOut || dragged->kind == PortKind::EventOut;
  int existing = 0;
  for (const DocLink& l : doc_->links()) existing += l.to == port_label;
  const std::string fresh = "new.";
  const PortSpec* best = nullptr;
  int best_rank = 3;
  for (const PortSpec& s : t->ports) {
    const std::string other = fresh + s.name;
    const bool ok = dragged_is_source
                        ? !skygraph::checkLink({port_label.toStdString(), dragged, 0},
                                               {other, &s, 0})
                        : !skygraph::checkLink({other, &s, 0},
                                               {port_label.toStdString(), dragged, existing});
    if (!ok) continue;
    if (const int r = fitRank(s, *dragged); r < best_rank) {
      best = &s;
      best_rank = r;
    }
  }
  return best ? QString::fromStdString(best->name) : QString();
}

QStringList GraphScene::typesAccepting(const QString& port_label) const {
  QStringList out;
  for (const NodeType& t : doc_->registry().all()) {
    const QString name = QString::fromStdString(t.info.name);
    if (!acceptingPort(name, port_label).isEmpty()) out << name;
  }
  for (const QString& c : doc_->compositeNames())
    if (!out.contains(c) && !acceptingPort(c, port_label).isEmpty()) out << c;
  return out;
}

QString GraphScene::addLinkedNode(const QString& type, const QString& port_label,
                                  const QPointF& at) {
  const QString port = acceptingPort(type, port_label);
  if (port.isEmpty()) return {};
  DocNode n;
  n.id = doc_->freshId(type.toLower());
  n.type = type;
  // A probe of the node, never shown, tells where its port sits, so that the port lands where
  // the link was let go.
  NodeItem probe(n, doc_->nodeType(type));
  probe.setScale(presentation_scale_);
  PortItem* p = probe.port(port);
  n.pos = at - (p ? p->pos() * presentation_scale_ : QPointF());
  n.pos = QPointF(std::round(n.pos.x()), std::round(n.pos.y()));
  const bool new_is_target = p && p->isInput();
  const DocLink link = new_is_target ? DocLink{port_label, n.id + '.' + port}
                                     : DocLink{n.id + '.' + port, port_label};
  undo_->push(new AddItemsCommand(doc_, {n}, {link}, tr("Add %1 linked to %2").arg(n.id, port_label)));
  clearSelection();
  if (NodeItem* item = nodes_.value(n.id)) item->setSelected(true);
  return n.id;
}

QString GraphScene::renameNode(const QString& id, const QString& new_id) {
  const QString name = new_id.trimmed();
  if (!doc_->node(id)) return tr("There is no node '%1'.").arg(id);
  if (name == id) return {};
  if (name.isEmpty()) return tr("A node needs an id.");
  // Links name ports "node.port" and split at the last dot; spaces would not survive a file.
  static const QRegularExpression allowed("^[A-Za-z_][A-Za-z0-9_/\\-]*$");
  if (!allowed.match(name).hasMatch())
    return tr("An id starts with a letter and holds letters, digits, '_', '-' or '/'.");
  if (doc_->node(name)) return tr("'%1' is taken.").arg(name);
  undo_->push(new RenameNodeCommand(doc_, id, name));
  return {};
}

void GraphScene::disconnectPort(const QString& port_label) {
  std::vector<DocLink> links;
  for (const DocLink& l : doc_->links())
    if (l.from == port_label || l.to == port_label) links.push_back(l);
  if (links.empty()) return;
  auto* cmd = new RemoveItemsCommand(doc_, {}, links);
  cmd->setText(tr("Disconnect %1").arg(port_label));
  undo_->push(cmd);
}

QRectF GraphScene::nodeRect(const QString& id) const {
  NodeItem* n = nodes_.value(id);
  return n ? n->mapRectToScene(n->card()) : QRectF();
}

void GraphScene::pushMoves(const QHash<QString, QPointF>& to, const QString& text) {
  QStringList ids;
  std::vector<QPointF> from, dest;
  for (const DocNode& n : doc_->nodes()) {
    auto it = to.find(n.id);
    if (it == to.end() || n.pos == *it) continue;
    ids << n.id;
    from.push_back(n.pos);
    dest.push_back(*it);
  }
  if (ids.isEmpty()) return;
  // In a macro of its own: a bare move would merge with the next move of the same nodes, and
  // one undo would then take back both.
  undo_->beginMacro(text);
  undo_->push(new MoveNodesCommand(doc_, ids, from, dest));
  undo_->endMacro();
}

void GraphScene::autoLayout() {
  const std::vector<DocNode>& nodes = doc_->nodes();
  if (nodes.empty()) return;
  QHash<QString, int> index;
  std::vector<QSizeF> sizes;
  QPointF corner(std::numeric_limits<qreal>::max(), std::numeric_limits<qreal>::max());
  for (const DocNode& n : nodes) {
    index.insert(n.id, int(sizes.size()));
    const QRectF r = nodeRect(n.id);
    sizes.push_back(r.isValid() ? r.size() : QSizeF(150, 80));
    corner.setX(std::min(corner.x(), n.pos.x()));
    corner.setY(std::min(corner.y(), n.pos.y()));
  }
  std::vector<LayoutEdge> edges;
  for (const DocLink& l : doc_->links()) {
    const QString a = nodeOf(l.from), b = nodeOf(l.to);
    if (!index.contains(a) || !index.contains(b)) continue;
    PortItem* pa = portItem(l.from);
    PortItem* pb = portItem(l.to);
    LayoutEdge e;
    e.from = index[a];
    e.to = index[b];
    e.data = !(pa && pa->isEvent());
    e.from_y = pa ? pa->pos().y() * presentation_scale_ : 0;
    e.to_y = pb ? pb->pos().y() * presentation_scale_ : 0;
    edges.push_back(e);
  }
  LayoutOptions options;
  options.column_gap *= presentation_scale_;
  options.row_gap *= presentation_scale_;
  const std::vector<QPointF> at = layeredLayout(sizes, edges, options);
  QHash<QString, QPointF> to;
  for (const DocNode& n : nodes) to.insert(n.id, at[index[n.id]] + corner);
  pushMoves(to, tr("Auto-layout"));
}

void GraphScene::alignSelection(Align how) {
  const QStringList ids = selectedNodeIds();
  if (ids.size() < 2) return;
  QRectF all;
  for (const QString& id : ids) all |= nodeRect(id);
  QHash<QString, QPointF> to;
  for (const QString& id : ids) {
    const QRectF r = nodeRect(id);
    QPointF d;
    switch (how) {
      case Align::Left: d.setX(all.left() - r.left()); break;
      case Align::Right: d.setX(all.right() - r.right()); break;
      case Align::Top: d.setY(all.top() - r.top()); break;
      case Align::Bottom: d.setY(all.bottom() - r.bottom()); break;
      case Align::HorizontalCenter: d.setX(all.center().x() - r.center().x()); break;
      case Align::VerticalCenter: d.setY(all.center().y() - r.center().y()); break;
    }
    const QPointF p = doc_->node(id)->pos + d;
    to.insert(id, QPointF(std::round(p.x()), std::round(p.y())));
  }
  pushMoves(to, tr("Align %n node(s)", nullptr, int(ids.size())));
}

void GraphScene::distributeSelection(Qt::Orientation orientation) {
  QStringList ids = selectedNodeIds();
  if (ids.size() < 3) return;
  const bool h = orientation == Qt::Horizontal;
  std::stable_sort(ids.begin(), ids.end(), [&](const QString& a, const QString& b) {
    return h ? nodeRect(a).left() < nodeRect(b).left() : nodeRect(a).top() < nodeRect(b).top();
  });
  qreal total = 0;
  for (const QString& id : ids) total += h ? nodeRect(id).width() : nodeRect(id).height();
  const QRectF first = nodeRect(ids.front()), last = nodeRect(ids.back());
  const qreal span = h ? last.right() - first.left() : last.bottom() - first.top();
  const qreal gap = (span - total) / (ids.size() - 1);
  QHash<QString, QPointF> to;
  qreal cursor = h ? first.left() : first.top();
  for (const QString& id : ids) {
    const QRectF r = nodeRect(id);
    QPointF p = doc_->node(id)->pos;
    if (h)
      p.setX(std::round(p.x() + cursor - r.left()));
    else
      p.setY(std::round(p.y() + cursor - r.top()));
    to.insert(id, p);
    cursor += (h ? r.width() : r.height()) + gap;
  }
  pushMoves(to, tr("Distribute %n node(s)", nullptr, int(ids.size())));
}

void GraphScene::applyLinkStyle(LinkItem* item) const {
  const bool event = item->from()->isEvent();
  item->setVisible(!(event && event_links_ == EventLinks::Hide));
  item->setFaded(event && event_links_ == EventLinks::Fade);
}

void GraphScene::setEventLinks(EventLinks mode) {
  event_links_ = mode;
  for (LinkItem* l : std::as_const(links_)) {
    applyLinkStyle(l);
    // A hidden link cannot be seen, so it must not be deleted with the selection either.
    if (!l->isVisible()) l->setSelected(false);
  }
}

void GraphScene::setPresentationScale(double scale) {
  scale = std::clamp(scale, 0.5, 3.0);
  if (std::abs(scale - presentation_scale_) < 1e-9) return;
  presentation_scale_ = scale;
  for (NodeItem* n : std::as_const(nodes_)) {
    n->setScale(scale);
    n->updateLinks();
  }
  rerouteLinks();
}

void GraphScene::scheduleReroute() {
  if (reroute_pending_) return;
  reroute_pending_ = true;
  // After the event loop turns: a paste of fifty nodes routes once, not fifty times.
  QTimer::singleShot(0, this, [this] { rerouteLinks(); });
}

void GraphScene::scheduleRebundle() {
  if (rebundle_pending_ || reroute_pending_) return;
  rebundle_pending_ = true;
  QTimer::singleShot(0, this, [this] {
    if (!rebundle_pending_) return;  // a full reroute came first
    rebundle_pending_ = false;
    if (bundle_links_) bundleLinks(false);
  });
}

void GraphScene::rerouteLinks() {
  reroute_pending_ = false;
  rebundle_pending_ = false;
  if (bundle_links_) {
    bundleLinks(true);
    return;
  }
  for (LinkItem* l : std::as_const(links_)) l->updatePath();
}

void GraphScene::setLinkBundling(bool on) {
  if (on == bundle_links_) return;
  bundle_links_ = on;
  if (on) {
    bundleLinks(true);
    return;
  }
  for (LinkItem* l : std::as_const(links_)) {
    // Backward links, which have no bundle, lose their shared depth.
    if (l->bundle())
      l->setBundle(std::nullopt);
    else
      l->reroute();
  }
}

void GraphScene::bundleLinks(bool reroute_all) {
  std::vector<LinkItem*> items;
  std::vector<BundleInput> inputs;
  items.reserve(links_.size());
  inputs.reserve(links_.size());
  for (LinkItem* l : std::as_const(links_)) {
    items.push_back(l);
    inputs.push_back({l->from()->anchor(), l->to()->anchor(), quintptr(l->from()->node()),
                      quintptr(l->to()->node()), l->from()->isEvent()});
  }
  const std::vector<std::optional<BundleRoute>> routes = bundleRoutes(inputs);
  for (size_t i = 0; i < items.size(); ++i) {
    if (routes[i] != items[i]->bundle())
      items[i]->setBundle(routes[i]);
    else if (reroute_all)
      items[i]->reroute();
  }
}

}  // namespace skygraph::app
