#include "app/canvas/node_item.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QStyleOptionGraphicsItem>
#include <algorithm>
#include <cmath>

#include "app/canvas/canvas_colors.h"
#include "app/canvas/link_item.h"

namespace skygraph::app {
namespace {

constexpr qreal kCorner = 7;
constexpr qreal kBand = 5;
constexpr qreal kPad = 12;
constexpr qreal kTitleHeight = 20;
constexpr qreal kSubtitleHeight = 15;
constexpr qreal kHeaderHeight = kBand + 5 + kTitleHeight + kSubtitleHeight + 5;
constexpr qreal kRowHeight = 20;
constexpr qreal kColumnGap = 24;
constexpr qreal kMinWidth = 150;

QFont titleFont() {
  QFont f;
  f.setPointSizeF(10);
  f.setBold(true);
  return f;
}

QFont subtitleFont() {
  QFont f;
  f.setPointSizeF(NodeItem::kSmallestTextPoints);
  return f;
}

QFont badgeFont() {
  QFont f;
  f.setPointSizeF(7.5);
  f.setBold(true);
  return f;
}

QString nodeToolTip(const QString& type, const NodeType* t) {
  if (!t)
    return "<b>" + type.toHtmlEscaped() +
           "</b><br>No node type of this name in this build: the node is kept as it is, but the "
           "graph will not run until it is replaced.";
  return "<b>" + type.toHtmlEscaped() + "</b> <i>(" +
         QString::fromStdString(t->info.category).toHtmlEscaped() + ")</i><br>" +
         QString::fromStdString(t->info.help).toHtmlEscaped();
}

// A child item so that it has its own tooltip, the list of problems, apart from the node's help.
class ProblemBadge : public QGraphicsItem {
 public:
  explicit ProblemBadge(QGraphicsItem* parent) : QGraphicsItem(parent) { setZValue(2); }

  void setProblems(const QStringList& problems) {
    prepareGeometryChange();
    count_ = QString::number(problems.size());
    QString tip = "<b>" + QString(problems.size() == 1 ? "1 problem" : count_ + " problems") +
                  "</b><ul style='margin-left:-20px'>";
    for (const QString& p : problems) tip += "<li>" + p.toHtmlEscaped() + "</li>";
    setToolTip(tip + "</ul>");
  }

  QRectF boundingRect() const override {
    const qreal w = std::max(18.0, QFontMetricsF(badgeFont()).horizontalAdvance(count_) + 10);
    return QRectF(-w / 2, -9, w, 18);
  }

  void paint(QPainter* painter, const QStyleOptionGraphicsItem*, QWidget*) override {
    painter->setRenderHint(QPainter::Antialiasing);
    painter->setPen(QPen(Qt::white, 1.5));
    painter->setBrush(QColor(210, 40, 40));
    const QRectF r = boundingRect().adjusted(1, 1, -1, -1);
    painter->drawRoundedRect(r, r.height() / 2, r.height() / 2);
    painter->setFont(badgeFont());
    painter->setPen(Qt::white);
    painter->drawText(r, Qt::AlignCenter, count_);
  }

 private:
  QString count_;
};

}  // namespace

NodeItem::NodeItem(const DocNode& node, const NodeType* type)
    : id_(node.id), type_name_(node.type), known_type_(type != nullptr) {
  setFlags(ItemIsMovable | ItemIsSelectable | ItemSendsGeometryChanges);
  setCacheMode(DeviceCoordinateCache);
  setToolTip(nodeToolTip(type_name_, type));
  if (type) {
    category_ = QString::fromStdString(type->info.category);
    for (const PortSpec& s : type->ports) {
      PortItem::Info info{QString::fromStdString(s.name), s.kind,
                          s.type ? QString::fromStdString(s.type->name) : QString(),
                          QString::fromStdString(s.help), s.required};
      ports_.push_back(new PortItem(this, std::move(info)));
    }
  }
  setPos(node.pos);
  layout();
}

void NodeItem::setId(const QString& id) {
  id_ = id;
  layout();
  update();
}

PortItem* NodeItem::port(const QString& name) const {
  for (PortItem* p : ports_)
    if (p->name() == name) return p;
  return nullptr;
}

PortItem* NodeItem::addPort(PortItem::Info info) {
  ports_.push_back(new PortItem(this, std::move(info)));
  layout();
  return ports_.back();
}

void NodeItem::layout() {
  prepareGeometryChange();
  std::vector<PortItem*> left, right;
  qreal left_w = 0, right_w = 0;
  for (PortItem* p : ports_) {
    (p->isInput() ? left : right).push_back(p);
    (p->isInput() ? left_w : right_w) =
        std::max(p->isInput() ? left_w : right_w, PortItem::textWidth(p->name()));
  }
  const qreal title_w = QFontMetricsF(titleFont()).horizontalAdvance(id_);
  const qreal subtitle_w =
      QFontMetricsF(subtitleFont()).horizontalAdvance(type_name_ + "  (unknown)");
  qreal w = std::max({kMinWidth, title_w + 2 * kPad + 12, subtitle_w + 2 * kPad,
                      left_w + right_w + kColumnGap + 2 * kPad});
  w = std::ceil(w / 10) * 10;  // whole tens keep a column of nodes aligned
  const size_t rows = std::max<size_t>(std::max(left.size(), right.size()), 1);
  size_ = QSizeF(w, kHeaderHeight + rows * kRowHeight + 8);

  for (size_t i = 0; i < left.size(); ++i) {
    left[i]->setPos(0, kHeaderHeight + (i + 0.5) * kRowHeight);
    left[i]->setLabelWidth(left_w);
  }
  for (size_t i = 0; i < right.size(); ++i) {
    right[i]->setPos(w, kHeaderHeight + (i + 0.5) * kRowHeight);
    right[i]->setLabelWidth(right_w);
  }
  if (badge_) badge_->setPos(w - 4, 4);
  updateLinks();
}

QRectF NodeItem::boundingRect() const {
  return QRectF(QPointF(0, 0), size_).adjusted(-3, -3, 3, 3);
}

QPainterPath NodeItem::shape() const {
  QPainterPath p;
  p.addRoundedRect(QRectF(QPointF(0, 0), size_), kCorner, kCorner);
  return p;
}

void NodeItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget*) {
  const QRectF box(QPointF(0, 0), size_);
  const QColor band = known_type_ ? categoryColor(category_) : QColor(200, 60, 60);
  // Zoomed far out (a graph of thousands of nodes at fit) the text is too small to read: a
  // card in the category's colour says as much and paints in a fraction of the time.
  if (option && option->levelOfDetailFromTransform(painter->worldTransform()) < 0.25) {
    painter->setPen(isSelected() ? QPen(QColor(42, 130, 218), 0) : Qt::NoPen);
    painter->setBrush(band.lighter(130));
    painter->drawRect(box);
    return;
  }
  painter->setRenderHint(QPainter::Antialiasing);

  // A soft shadow lifts the node off the grid.
  painter->setPen(Qt::NoPen);
  painter->setBrush(QColor(0, 0, 0, 28));
  painter->drawRoundedRect(box.translated(1.5, 2.5), kCorner, kCorner);

  QPainterPath outline;
  outline.addRoundedRect(box, kCorner, kCorner);
  painter->setBrush(QColor(252, 252, 253));
  painter->drawPath(outline);

  painter->save();
  painter->setClipPath(outline);
  const QColor header = QColor::fromHsv(band.hsvHue(), 28, 247);
  painter->fillRect(QRectF(0, 0, box.width(), kHeaderHeight), header);
  painter->fillRect(QRectF(0, 0, box.width(), kBand), band);
  painter->restore();
  painter->setPen(QPen(QColor(0, 0, 0, 30), 1));
  painter->drawLine(QPointF(0.5, kHeaderHeight), QPointF(box.width() - 0.5, kHeaderHeight));

  const QRectF text_area = box.adjusted(kPad, kBand + 5, -kPad, 0);
  painter->setFont(titleFont());
  painter->setPen(QColor(25, 25, 30));
  painter->drawText(QRectF(text_area.left(), text_area.top(), text_area.width(), kTitleHeight),
                    Qt::AlignLeft | Qt::AlignVCenter, id_);
  painter->setFont(subtitleFont());
  painter->setPen(known_type_ ? QColor(95, 95, 105) : QColor(190, 30, 30));
  painter->drawText(
      QRectF(text_area.left(), text_area.top() + kTitleHeight, text_area.width(), kSubtitleHeight),
      Qt::AlignLeft | Qt::AlignVCenter, known_type_ ? type_name_ : type_name_ + "  (unknown)");

  painter->setBrush(Qt::NoBrush);
  if (isSelected()) {
    painter->setPen(QPen(QColor(45, 125, 245, 70), 6));
    painter->drawRoundedRect(box, kCorner, kCorner);
    painter->setPen(QPen(QColor(45, 125, 245), 2));
  } else {
    painter->setPen(QPen(QColor(120, 124, 132), 1));
  }
  painter->drawRoundedRect(box, kCorner, kCorner);
}

void NodeItem::setProblems(const QStringList& problems) {
  problems_ = problems;
  if (problems.isEmpty()) {
    delete badge_;
    badge_ = nullptr;
    return;
  }
  if (!badge_) badge_ = new ProblemBadge(this);
  static_cast<ProblemBadge*>(badge_)->setProblems(problems);
  badge_->setPos(size_.width() - 4, 4);
}

void NodeItem::updateLinks() {
  for (PortItem* p : ports_)
    for (LinkItem* l : p->links()) l->updatePath();
}

QVariant NodeItem::itemChange(GraphicsItemChange change, const QVariant& value) {
  if (change == ItemPositionHasChanged) updateLinks();
  if (change == ItemSelectedHasChanged) setZValue(value.toBool() ? 1 : 0);
  return QGraphicsItem::itemChange(change, value);
}

}  // namespace skygraph::app
