// One port of a node on the canvas: a small mark on the node's edge, colored by its value type,
// with its name beside it. Data ports are circles and events diamonds, so that the two kinds,
// which never link to each other, look different at a glance.
#pragma once

#include <QFont>
#include <QGraphicsItem>
#include <QString>
#include <vector>

#include "engine/core/port.h"

namespace skygraph::app {

class LinkItem;
class NodeItem;

class PortItem : public QGraphicsItem {
 public:
  enum { Type = UserType + 2 };

  // What the canvas knows of a port: the registry's spec, or a guess from the links when the
  // node's type is unknown (type_name empty).
  struct Info {
    QString name;
    PortKind kind = PortKind::DataIn;
    QString type_name;
    QString help;
    bool required = false;
  };

  // How the port answers the link being dragged: a ring tells where the link may go.
  enum class DropState { None, Accepts, Hovered };

  PortItem(NodeItem* node, Info info);

  int type() const override { return Type; }
  QRectF boundingRect() const override;
  QPainterPath shape() const override;
  void paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget* widget) override;

  NodeItem* node() const { return node_; }
  const Info& info() const { return info_; }
  const QString& name() const { return info_.name; }
  QString label() const;  // "node.port", as links name it
  bool isInput() const;   // in-ports and slots sit on the left
  bool isEvent() const;
  QColor color() const;

  // Where links attach, in scene coordinates.
  QPointF anchor() const { return scenePos(); }

  void setLabelWidth(qreal width);  // the room the node gives to the name
  static qreal textWidth(const QString& name);
  static QFont labelFont();

  void attach(LinkItem* link);
  void detach(LinkItem* link);
  const std::vector<LinkItem*>& links() const { return links_; }

  void setDropState(DropState s);
  DropState dropState() const { return drop_state_; }

 protected:
  void hoverEnterEvent(QGraphicsSceneHoverEvent* event) override;
  void hoverLeaveEvent(QGraphicsSceneHoverEvent* event) override;

 private:
  QPainterPath markPath(qreal r) const;

  NodeItem* node_;
  Info info_;
  qreal label_width_ = 0;
  std::vector<LinkItem*> links_;
  DropState drop_state_ = DropState::None;
  bool hovered_ = false;
};

}  // namespace skygraph::app
