// A node on the canvas: a rounded box with its id, its type and its category's color, in-ports
// and slots on the left, out-ports and signals on the right. It shows a DocNode; it never
// changes the document itself (the scene turns a drag into a move command).
#pragma once

#include <QGraphicsItem>
#include <QString>
#include <QStringList>
#include <vector>

#include "app/canvas/port_item.h"
#include "app/document/graph_document.h"

namespace skygraph::app {

class NodeItem : public QGraphicsItem {
 public:
  enum { Type = UserType + 1 };

  // `type` is null when the registry has no such node type: the node is still drawn, with the
  // ports that its links name (addPort), so that an unknown node loses nothing.
  NodeItem(const DocNode& node, const NodeType* type);

  // The size of the smallest text on a node (its type line): what must stay legible when fitting.
  static constexpr qreal kSmallestTextPoints = 8;

  int type() const override { return Type; }
  QRectF boundingRect() const override;
  QPainterPath shape() const override;
  void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

  const QString& id() const { return id_; }
  void setId(const QString& id);
  const QString& typeName() const { return type_name_; }
  bool isKnownType() const { return known_type_; }

  // The card without shadow or halo, in item coordinates.
  QRectF card() const { return QRectF(QPointF(0, 0), size_); }

  PortItem* port(const QString& name) const;
  const std::vector<PortItem*>& ports() const { return ports_; }
  PortItem* addPort(PortItem::Info info);

  // Problems the checks found in this node: a red badge with their count, listed in its tooltip.
  void setProblems(const QStringList& problems);
  const QStringList& problems() const { return problems_; }
  QGraphicsItem* problemBadge() const { return badge_; }

  // Every link of every port follows when the node moves.
  void updateLinks();

 protected:
  QVariant itemChange(GraphicsItemChange change, const QVariant& value) override;

 private:
  void layout();

  QString id_;
  QString type_name_;
  QString category_;
  bool known_type_ = false;
  std::vector<PortItem*> ports_;
  QStringList problems_;
  QGraphicsItem* badge_ = nullptr;
  QSizeF size_;
};

}  // namespace skygraph::app
