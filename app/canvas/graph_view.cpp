#include "app/canvas/graph_view.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QClipboard>
#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QInputDialog>
#include <QKeyEvent>
#include <QMenu>
#include <QMimeData>
#include <QPainter>
#include <QScrollBar>
#include <QSvgGenerator>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "app/canvas/canvas_colors.h"
#include "app/canvas/graph_scene.h"
#include "app/canvas/link_item.h"
#include "app/canvas/minimap.h"
#include "app/canvas/node_item.h"
#include "app/canvas/port_item.h"
#include "app/document/commands.h"

namespace skygraph::app {
namespace {

constexpr qreal kZoomStep = 1.25;
constexpr qreal kGrid = 20;
constexpr int kGridMajorEvery = 5;
const QSize kMinimapSize(200, 130);
constexpr int kMinimapMargin = 10;
// Tried in turn until the minimap covers no node: full size, then smaller.
constexpr double kMinimapShrink[] = {1.0, 0.75, 0.5};
constexpr qreal kExportMargin = 30;
constexpr double kPresentationScale = 1.5;
// Where a dropped type's node goes relative to the drop point: the cursor on its title.
const QPointF kDropGrab(24, 14);

}  // namespace

GraphView::GraphView(GraphScene* scene, QWidget* parent)
    : QGraphicsView(scene, parent), scene_(scene) {
  setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing |
                 QPainter::SmoothPixmapTransform);
  setDragMode(RubberBandDrag);
  setRubberBandSelectionMode(Qt::IntersectsItemShape);
  // Zoom and scroll are done by hand about the mouse; the anchors would fight that.
  setTransformationAnchor(NoAnchor);
  setResizeAnchor(AnchorViewCenter);
  setViewportUpdateMode(SmartViewportUpdate);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setFrameShape(QFrame::NoFrame);
  setFocusPolicy(Qt::StrongFocus);

  minimap_ = new Minimap(this);
  minimap_->resize(kMinimapSize);
  minimap_->hide();

  connect(scene_, &QGraphicsScene::changed, this, [this] {
    updateSceneRect();
    updateMinimap();
  });
  connect(scene_, &GraphScene::quickAddRequested, this, &GraphView::openQuickAdd);
  connect(scene_, &GraphScene::linkDroppedOnEmpty, this, &GraphView::openLinkedQuickAdd);
  // The empty-canvas hint comes and goes with the first node.
  GraphDocument* doc = scene_->document();
  for (auto signal : {&GraphDocument::nodeAdded, &GraphDocument::nodeRemoved})
    connect(doc, signal, viewport(), [this] { viewport()->update(); });
  connect(doc, &GraphDocument::reset, viewport(), [this] { viewport()->update(); });
  setAcceptDrops(true);
  createActions();
  updateSceneRect();
}

void GraphView::createActions() {
  auto make = [this](const QString& text, const QKeySequence& keys, auto slot) {
    auto* a = new QAction(text, this);
    a->setShortcut(keys);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  using A = GraphScene::Align;
  arrange_actions_ = {
      make(tr("Auto-&Layout"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_L),
           [this] { scene_->autoLayout(); }),
      make(tr("Align &Left"), QKeySequence(Qt::ALT | Qt::SHIFT | Qt::Key_Left),
           [this] { scene_->alignSelection(A::Left); }),
      make(tr("Align &Right"), QKeySequence(Qt::ALT | Qt::SHIFT | Qt::Key_Right),
           [this] { scene_->alignSelection(A::Right); }),
      make(tr("Align &Top"), QKeySequence(Qt::ALT | Qt::SHIFT | Qt::Key_Up),
           [this] { scene_->alignSelection(A::Top); }),
      make(tr("Align &Bottom"), QKeySequence(Qt::ALT | Qt::SHIFT | Qt::Key_Down),
           [this] { scene_->alignSelection(A::Bottom); }),
      make(tr("Align &Centers Vertically"), QKeySequence(),
           [this] { scene_->alignSelection(A::HorizontalCenter); }),
      make(tr("Align Centers &Horizontally"), QKeySequence(),
           [this] { scene_->alignSelection(A::VerticalCenter); }),
      make(tr("Distribute Hori&zontally"), QKeySequence(),
           [this] { scene_->distributeSelection(Qt::Horizontal); }),
      make(tr("Distribute &Vertically"), QKeySequence(),
           [this] { scene_->distributeSelection(Qt::Vertical); }),
  };
  arrange_actions_[0]->setObjectName("autoLayout");
  const char* names[] = {"alignLeft",          "alignRight",          "alignTop",
                         "alignBottom",        "alignCentersVertically", "alignCentersHorizontally",
                         "distributeHorizontally", "distributeVertically"};
  for (int i = 0; i < 8; ++i) arrange_actions_[i + 1]->setObjectName(names[i]);

  minimap_action_ = new QAction(tr("&Minimap"), this);
  minimap_action_->setObjectName("showMinimap");
  minimap_action_->setCheckable(true);
  minimap_action_->setChecked(true);
  minimap_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_M));
  connect(minimap_action_, &QAction::toggled, this, &GraphView::setMinimapEnabled);

  auto* group = new QActionGroup(this);
  using E = GraphScene::EventLinks;
  auto event_mode = [&](const QString& text, const char* name, E mode) {
    auto* a = new QAction(text, group);
    a->setObjectName(name);
    a->setCheckable(true);
    a->setChecked(mode == scene_->eventLinks());
    connect(a, &QAction::triggered, this, [this, mode] { scene_->setEventLinks(mode); });
    return a;
  };
  QAction* show_events = event_mode(tr("Show &Event Links"), "showEventLinks", E::Show);
  QAction* fade_events = event_mode(tr("&Fade Event Links"), "fadeEventLinks", E::Fade);
  QAction* hide_events = event_mode(tr("&Hide Event Links"), "hideEventLinks", E::Hide);

  auto* bundle = new QAction(tr("&Bundle Links"), this);
  bundle->setObjectName("bundleLinks");
  bundle->setCheckable(true);
  bundle->setChecked(scene_->bundlesLinks());
  connect(bundle, &QAction::toggled, this, [this](bool on) { scene_->setLinkBundling(on); });

  presentation_action_ = new QAction(tr("&Presentation Mode"), this);
  presentation_action_->setObjectName("presentationMode");
  presentation_action_->setCheckable(true);
  presentation_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_P));
  connect(presentation_action_, &QAction::toggled, this,
          [this](bool on) { setPresentationScale(on ? kPresentationScale : 1.0); });
  view_actions_ = {minimap_action_, show_events, fade_events,
                   hide_events,     bundle,      presentation_action_};
}

QList<QAction*> GraphView::arrangeActions() const {
  return arrange_actions_;
}

QList<QAction*> GraphView::viewActions() const {
  return view_actions_;
}

double GraphView::presentationScale() const { return presentation_scale_; }

void GraphView::setPresentationScale(double scale) {
  // The view zooms in rather than the nodes growing where they stand: grown nodes would cover
  // their neighbours in every tightly laid-out graph.
  presentation_scale_ = std::clamp(scale, 1.0, 3.0);
  if (presentation_action_) {
    const QSignalBlocker block(presentation_action_);
    presentation_action_->setChecked(presentation_scale_ > 1.0);
  }
  fitAll();
}

void GraphView::setMinimapEnabled(bool on) {
  minimap_enabled_ = on;
  if (minimap_action_ && minimap_action_->isChecked() != on) minimap_action_->setChecked(on);
  updateMinimap();
}

void GraphView::setComposites(const std::vector<Palette::Composite>& composites) {
  composites_ = composites;
}

void GraphView::updateSceneRect() {
  // Room to pan well past the graph on every side, and never less than what is on screen, so
  // that the view does not jump when the graph shrinks.
  const qreal margin = std::max(viewport()->width(), viewport()->height()) / zoom();
  QRectF r = scene_->contentRect().adjusted(-margin, -margin, margin, margin);
  r = r.united(mapToScene(viewport()->rect()).boundingRect());
  if (r != sceneRect()) setSceneRect(r);
}

void GraphView::updateMinimap() {
  const QRectF items = scene_->contentRect();
  const QRectF visible = mapToScene(viewport()->rect()).boundingRect();
  bool show = minimap_enabled_ && !items.isEmpty() && !visible.contains(items);
  if (show) {
    // The first corner, at the largest size, where no node is under it: a map that hides the
    // node being worked on is worse than none, so with no such place it stays hidden.
    show = false;
    const QRect area = viewport()->geometry();
    for (double shrink : kMinimapShrink) {
      const QSize size = (QSizeF(kMinimapSize) * shrink).toSize();
      const QPoint corners[] = {
          {area.right() - size.width() - kMinimapMargin, area.bottom() - size.height() - kMinimapMargin},
          {area.left() + kMinimapMargin, area.bottom() - size.height() - kMinimapMargin},
          {area.right() - size.width() - kMinimapMargin, area.top() + kMinimapMargin},
          {area.left() + kMinimapMargin, area.top() + kMinimapMargin},
      };
      for (const QPoint& at : corners) {
        const QRect r(at, size);
        const QRect in_viewport = r.translated(-area.topLeft()).adjusted(-4, -4, 4, 4);
        const QList<QGraphicsItem*> under = QGraphicsView::items(in_viewport, Qt::IntersectsItemBoundingRect);
        const bool covers = std::any_of(under.begin(), under.end(), [](QGraphicsItem* i) {
          return i->type() == NodeItem::Type;
        });
        if (covers) continue;
        minimap_->setGeometry(r);
        show = true;
        break;
      }
      if (show) break;
    }
  }
  minimap_->setVisible(show);
  if (show) minimap_->update();
}

void GraphView::setZoom(qreal target, const QPoint& view_pos) {
  target = std::clamp(target, kMinZoom, kMaxZoom);
  const qreal factor = target / zoom();
  if (std::abs(factor - 1) < 1e-9) return;
  const QPointF anchor = mapToScene(view_pos);
  scale(factor, factor);
  updateSceneRect();
  const QPointF drift = mapFromScene(anchor) - QPointF(view_pos);
  horizontalScrollBar()->setValue(horizontalScrollBar()->value() + qRound(drift.x()));
  verticalScrollBar()->setValue(verticalScrollBar()->value() + qRound(drift.y()));
  updateMinimap();
}

void GraphView::zoomIn() {
  setZoom(zoom() * kZoomStep, viewport()->rect().center());
}
void GraphView::zoomOut() {
  setZoom(zoom() / kZoomStep, viewport()->rect().center());
}
void GraphView::resetZoom() {
  setZoom(1.0, viewport()->rect().center());
}

void GraphView::fitAll() {
  const QRectF items = scene_->contentRect();
  if (items.isEmpty()) {
    resetZoom();
    return;
  }
  const QRectF target = items.adjusted(-40, -40, 40, 40);
  const qreal fit =
      std::min(viewport()->width() / target.width(), viewport()->height() / target.height());
  // A small graph is shown at its natural size, not blown up.
  qreal z = std::clamp(fit, kMinZoom, 1.0);
  // Presenting, the text must stay readable: rather than shrink it further, show the start of
  // the data flow (the left) and let the audience be walked through the rest.
  if (presentation_scale_ > 1.0) {
    const double text_px = NodeItem::kSmallestTextPoints * logicalDpiY() / 72.0;
    z = std::min(std::max(z * presentation_scale_, kMinLabelPixels / text_px), kMaxZoom);
  }
  setTransform(QTransform::fromScale(z, z));
  updateSceneRect();
  QPointF center = target.center();
  const QSizeF shown(viewport()->width() / z, viewport()->height() / z);
  if (shown.width() < target.width()) center.setX(target.left() + shown.width() / 2);
  if (shown.height() < target.height()) center.setY(target.top() + shown.height() / 2);
  centerOn(center);
  updateMinimap();
}

QString GraphView::addNodeAtCenter(const QString& type) {
  QPointF at = mapToScene(viewport()->rect().center()) - QPointF(75, 40);
  // Several adds in a row step down and right instead of stacking on one spot.
  auto taken = [this](const QPointF& p) {
    for (QGraphicsItem* i : scene_->items(QRectF(p, QSizeF(12, 12))))
      if (i->type() == NodeItem::Type && (i->pos() - p).manhattanLength() < 12) return true;
    return false;
  };
  for (int i = 0; i < 50 && taken(at); ++i) at += QPointF(30, 30);
  return scene_->addNode(type, at);
}

void GraphView::openLinkedQuickAdd(const QString& port_label, const QPointF& scene_pos,
                                   const QPoint& screen_pos) {
  if (quick_add_) quick_add_->close();
  quick_add_ = Palette::popup(scene_->document()->registry(), composites_, screen_pos, this);
  quick_add_->restrictTo(scene_->typesAccepting(port_label),
                         tr("Node types that can link to %1").arg(port_label));
  connect(quick_add_, &Palette::addRequested, this, [this, port_label, scene_pos](const QString& type) {
    scene_->addLinkedNode(type, port_label, scene_pos);
  });
}

void GraphView::openQuickAdd(const QPointF& scene_pos, const QPoint& screen_pos) {
  if (quick_add_) quick_add_->close();
  quick_add_ = Palette::popup(scene_->document()->registry(), composites_, screen_pos, this);
  connect(quick_add_, &Palette::addRequested, this,
          [this, scene_pos](const QString& type) { scene_->addNode(type, scene_pos); });
}

bool GraphView::event(QEvent* event) {
  // F1 and F2 act on the selected node even where the window binds them to something else.
  if (event->type() == QEvent::ShortcutOverride) {
    auto* key = static_cast<QKeyEvent*>(event);
    if ((key->key() == Qt::Key_F1 || key->key() == Qt::Key_F2) && !scene_->focusItem() &&
        !selectedSingleNode().isEmpty()) {
      event->accept();
      return true;
    }
  }
  // Tab would move the keyboard focus away; on the canvas it opens the quick-add palette.
  if (event->type() == QEvent::KeyPress) {
    auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == Qt::Key_Tab && key->modifiers() == Qt::NoModifier && !scene_->focusItem()) {
      QPoint at = viewport()->mapFromGlobal(QCursor::pos());
      if (!viewport()->rect().contains(at)) at = viewport()->rect().center();
      openQuickAdd(mapToScene(at), viewport()->mapToGlobal(at));
      return true;
    }
  }
  return QGraphicsView::event(event);
}

QColor GraphView::canvasColor() const {
  const bool dark = palette().color(QPalette::Window).lightness() < 128;
  return dark ? QColor(38, 40, 44) : QColor(245, 246, 248);
}

QString GraphView::emptyHint() {
  return tr("Drag a node type from the palette, press Tab to search,\n"
            "or open a shipped graph (File > Open)");
}

void GraphView::drawForeground(QPainter* painter, const QRectF& rect) {
  QGraphicsView::drawForeground(painter, rect);
  if (!scene_->document()->nodes().empty()) return;
  // In the viewport's own coordinates, so that the hint is the same size at any zoom.
  painter->save();
  painter->resetTransform();
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * 1.25);
  painter->setFont(f);
  const QColor bg = canvasColor();
  painter->setPen(readableOn(bg.lightness() < 128 ? QColor(170, 172, 180) : QColor(110, 112, 120), bg));
  painter->drawText(viewport()->rect().adjusted(20, 20, -20, -20),
                    Qt::AlignCenter | Qt::TextWordWrap, emptyHint());
  painter->restore();
}

void GraphView::drawBackground(QPainter* painter, const QRectF& rect) {
  // Follows the application's theme; the nodes stay light cards on either.
  const bool dark = palette().color(QPalette::Window).lightness() < 128;
  painter->fillRect(rect, canvasColor());
  const qreal z = zoom();
  // Fine lines only where they are far enough apart to read as a grid, not a grey wash.
  const bool minor = kGrid * z >= 8;
  const qreal step = kGrid * kGridMajorEvery;
  QPen minor_pen(dark ? QColor(48, 50, 55) : QColor(232, 234, 238), 0);
  QPen major_pen(dark ? QColor(60, 63, 69) : QColor(218, 221, 227), 0);
  const qreal first_x = std::floor(rect.left() / kGrid) * kGrid;
  const qreal first_y = std::floor(rect.top() / kGrid) * kGrid;
  for (qreal x = first_x; x <= rect.right(); x += kGrid) {
    const bool major = std::fmod(std::abs(x), step) < 0.5;
    if (!major && !minor) continue;
    painter->setPen(major ? major_pen : minor_pen);
    painter->drawLine(QPointF(x, rect.top()), QPointF(x, rect.bottom()));
  }
  for (qreal y = first_y; y <= rect.bottom(); y += kGrid) {
    const bool major = std::fmod(std::abs(y), step) < 0.5;
    if (!major && !minor) continue;
    painter->setPen(major ? major_pen : minor_pen);
    painter->drawLine(QPointF(rect.left(), y), QPointF(rect.right(), y));
  }
}

void GraphView::wheelEvent(QWheelEvent* event) {
  const int delta = event->angleDelta().y();
  if (delta == 0) {
    QGraphicsView::wheelEvent(event);
    return;
  }
  // One notch (120) is one zoom step; touchpads send smaller deltas and zoom smoothly.
  setZoom(zoom() * std::pow(kZoomStep, delta / 120.0), event->position().toPoint());
  event->accept();
}

void GraphView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::MiddleButton || (event->button() == Qt::LeftButton && space_held_)) {
    panning_ = true;
    pan_last_ = event->position().toPoint();
    updateCursor();
    event->accept();
    return;
  }
  QGraphicsView::mousePressEvent(event);
}

void GraphView::mouseMoveEvent(QMouseEvent* event) {
  if (panning_) {
    const QPoint p = event->position().toPoint();
    const QPoint d = p - pan_last_;
    pan_last_ = p;
    horizontalScrollBar()->setValue(horizontalScrollBar()->value() - d.x());
    verticalScrollBar()->setValue(verticalScrollBar()->value() - d.y());
    event->accept();
    return;
  }
  QGraphicsView::mouseMoveEvent(event);
}

void GraphView::mouseReleaseEvent(QMouseEvent* event) {
  if (panning_ && (event->button() == Qt::MiddleButton || event->button() == Qt::LeftButton)) {
    panning_ = false;
    updateSceneRect();
    updateCursor();
    event->accept();
    return;
  }
  QGraphicsView::mouseReleaseEvent(event);
}

void GraphView::keyPressEvent(QKeyEvent* event) {
  if (!scene_->focusItem() && event->modifiers() == Qt::NoModifier) {
    if (event->key() == Qt::Key_F1) {
      if (const QString id = selectedSingleNode(); !id.isEmpty()) {
        Q_EMIT helpRequested(scene_->document()->node(id)->type);
        event->accept();
        return;
      }
    } else if (event->key() == Qt::Key_F2 && !selectedSingleNode().isEmpty()) {
      renameSelected();
      event->accept();
      return;
    }
  }
  if (event->key() == Qt::Key_Space && !scene_->focusItem()) {
    if (!event->isAutoRepeat()) {
      space_held_ = true;
      updateCursor();
    }
    event->accept();
    return;
  }
  QGraphicsView::keyPressEvent(event);
}

void GraphView::keyReleaseEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Space && !event->isAutoRepeat() && space_held_) {
    space_held_ = false;
    updateCursor();
    event->accept();
    return;
  }
  QGraphicsView::keyReleaseEvent(event);
}

void GraphView::focusOutEvent(QFocusEvent* event) {
  // The release of a space held while focus left would never arrive.
  space_held_ = false;
  panning_ = false;
  updateCursor();
  QGraphicsView::focusOutEvent(event);
}

void GraphView::updateCursor() {
  if (panning_)
    viewport()->setCursor(Qt::ClosedHandCursor);
  else if (space_held_)
    viewport()->setCursor(Qt::OpenHandCursor);
  else
    viewport()->unsetCursor();
}

void GraphView::resizeEvent(QResizeEvent* event) {
  QGraphicsView::resizeEvent(event);
  updateSceneRect();
  updateMinimap();
}

void GraphView::scrollContentsBy(int dx, int dy) {
  QGraphicsView::scrollContentsBy(dx, dy);
  updateMinimap();
}


QString GraphView::selectedSingleNode() const {
  const QStringList ids = scene_->selectedNodeIds();
  return ids.size() == 1 ? ids.front() : QString();
}

void GraphView::renameSelected() {
  if (const QString id = selectedSingleNode(); !id.isEmpty()) askRename(id, {});
}

void GraphView::askRename(const QString& id, const QString& problem) {
  if (rename_dialog_) rename_dialog_->close();
  // Not exec(): a nested event loop under a canvas that the document can change from
  // elsewhere (a run, an undo from the menu) is asking for trouble.
  auto* dialog = new QInputDialog(this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->setWindowTitle(tr("Rename Node"));
  dialog->setLabelText(problem.isEmpty() ? tr("New id for '%1':").arg(id)
                                         : problem + "\n" + tr("New id for '%1':").arg(id));
  dialog->setTextValue(id);
  connect(dialog, &QInputDialog::textValueSelected, this, [this, id](const QString& text) {
    const QString why = scene_->renameNode(id, text);
    // Asked again, the reason above, as the dialog closes itself whatever the answer.
    if (!why.isEmpty()) QMetaObject::invokeMethod(this, [this, id, why] { askRename(id, why); }, Qt::QueuedConnection);
  });
  rename_dialog_ = dialog;
  dialog->open();
}

QMenu* GraphView::buildContextMenu(const QPoint& view_pos) {
  auto* menu = new QMenu(this);
  menu->setAttribute(Qt::WA_DeleteOnClose);
  const QPointF scene_pos = mapToScene(view_pos);
  PortItem* port = nullptr;
  NodeItem* node = nullptr;
  LinkItem* link = nullptr;
  for (QGraphicsItem* i : items(view_pos)) {
    if (i->type() == PortItem::Type) {
      port = static_cast<PortItem*>(i);
      break;
    }
    if (i->type() == NodeItem::Type) {
      node = static_cast<NodeItem*>(i);
      break;
    }
    if (i->type() == LinkItem::Type && i->isVisible()) {
      link = static_cast<LinkItem*>(i);
      break;
    }
  }
  const QPoint global = viewport()->mapToGlobal(view_pos);
  if (port) {
    menu->setObjectName("portMenu");
    const QString label = port->label();
    QAction* disconnect_all = menu->addAction(tr("Disconnect All Links of %1").arg(port->name()),
                                              this, [this, label] { scene_->disconnectPort(label); });
    disconnect_all->setObjectName("disconnectPort");
    disconnect_all->setEnabled(!port->links().empty());
    menu->addAction(tr("Add a Linked Node..."), this, [this, label, scene_pos, global] {
          // Beside the port, on its open side, rather than on top of its node.
          const QPointF at = scene_->portItem(label)->anchor() +
                             QPointF(scene_->portItem(label)->isInput() ? -120 : 120, 0);
          openLinkedQuickAdd(label, at, global);
        })->setObjectName("addLinkedNode");
  } else if (node) {
    menu->setObjectName("nodeMenu");
    if (!node->isSelected()) {
      scene_->clearSelection();
      node->setSelected(true);
    }
    const QString id = node->id();
    const QString type = node->typeName();
    menu->addAction(tr("&Delete"), this, [this] { scene_->deleteSelection(); })
        ->setObjectName("deleteNode");
    menu->addAction(tr("D&uplicate"), this, [this] { scene_->duplicateSelection(); })
        ->setObjectName("duplicateNode");
    QAction* rename = menu->addAction(tr("&Rename..."), this, [this, id] { askRename(id, {}); });
    rename->setObjectName("renameNode");
    rename->setShortcut(QKeySequence(Qt::Key_F2));
    QAction* help = menu->addAction(tr("&Help on %1").arg(type), this,
                                    [this, type] { Q_EMIT helpRequested(type); });
    help->setObjectName("nodeHelp");
    help->setShortcut(QKeySequence(Qt::Key_F1));
    if (scene_->document()->compositeNames().contains(type))
      menu->addAction(tr("&Open Composite"), this, [this, id] { Q_EMIT openCompositeRequested(id); })
          ->setObjectName("openComposite");
    if (scene_->selectedNodeIds().size() > 1) {
      QMenu* arrange = menu->addMenu(tr("&Arrange"));
      arrange->addActions(arrange_actions_.mid(1));
    }
  } else if (link) {
    menu->setObjectName("linkMenu");
    const DocLink l = link->link();
    menu->addAction(tr("&Delete Link"), this, [this, l] {
          scene_->undoStack()->push(new RemoveItemsCommand(scene_->document(), {}, {l}));
        })->setObjectName("deleteLink");
  } else {
    menu->setObjectName("canvasMenu");
    menu->addAction(tr("&Add Node..."), this, [this, scene_pos, global] { openQuickAdd(scene_pos, global); })
        ->setObjectName("addNode");
    QAction* paste = menu->addAction(tr("&Paste"), this, [this, scene_pos] {
      scene_->pasteJson(QApplication::clipboard()->text(), QPointF());
    });
    paste->setObjectName("paste");
    paste->setEnabled(!QApplication::clipboard()->text().isEmpty());
    menu->addAction(tr("Select &All"), this, [this] { scene_->selectAll(); })
        ->setObjectName("selectAll");
    menu->addSeparator();
    menu->addAction(arrange_actions_.front());
    menu->addAction(tr("&Fit"), this, &GraphView::fitAll)->setObjectName("fit");
  }
  context_menu_ = menu;
  return menu;
}

void GraphView::contextMenuEvent(QContextMenuEvent* event) {
  if (context_menu_) context_menu_->close();
  QMenu* menu = buildContextMenu(event->pos());
  menu->popup(event->globalPos());
  event->accept();
}

void GraphView::dragEnterEvent(QDragEnterEvent* event) {
  if (Palette::typeFrom(event->mimeData()).isEmpty()) {
    event->ignore();
    return;
  }
  event->acceptProposedAction();
}

void GraphView::dragMoveEvent(QDragMoveEvent* event) {
  if (Palette::typeFrom(event->mimeData()).isEmpty()) {
    event->ignore();
    return;
  }
  event->acceptProposedAction();
}

void GraphView::dropEvent(QDropEvent* event) {
  const QString type = Palette::typeFrom(event->mimeData());
  if (type.isEmpty()) {
    event->ignore();
    return;
  }
  QPointF at = mapToScene(event->position().toPoint()) - kDropGrab * scene_->presentationScale();
  scene_->addNode(type, QPointF(std::round(at.x()), std::round(at.y())));
  event->acceptProposedAction();
  setFocus();
}

QRectF GraphView::exportRect() const {
  QRectF r;
  for (QGraphicsItem* i : scene_->items())
    if (i->isVisible() && !i->parentItem() && i->type() != CalloutItem::Type) r |= i->sceneBoundingRect();
  return r.isEmpty() ? r : r.adjusted(-kExportMargin, -kExportMargin, kExportMargin, kExportMargin);
}

bool GraphView::exportImage(const QString& path, double scale) {
  const QRectF source = exportRect();
  if (source.isEmpty()) return false;
  // The picture shows the graph, not what the user happens to have selected or hovered.
  const QList<QGraphicsItem*> selected = scene_->selectedItems();
  scene_->clearSelection();
  // Cached items would go into an SVG as bitmaps, their text no longer text.
  std::vector<std::pair<QGraphicsItem*, QGraphicsItem::CacheMode>> cached;
  for (QGraphicsItem* i : scene_->items())
    if (i->cacheMode() != QGraphicsItem::NoCache) {
      cached.push_back({i, i->cacheMode()});
      i->setCacheMode(QGraphicsItem::NoCache);
    }
  auto draw = [&](QPainter& p, const QRectF& target) {
    p.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
    p.fillRect(target, canvasColor());
    scene_->render(&p, target, source, Qt::KeepAspectRatio);
  };
  bool ok = false;
  if (QFileInfo(path).suffix().compare("svg", Qt::CaseInsensitive) == 0) {
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(source.size().toSize());
    svg.setViewBox(QRectF(QPointF(0, 0), source.size()));
    svg.setTitle(scene_->document()->name());
    svg.setDescription(tr("A SkyGraph graph"));
    QPainter p;
    if (p.begin(&svg)) {
      draw(p, QRectF(QPointF(0, 0), source.size()));
      ok = p.end();
    }
  } else {
    QImage image((source.size() * scale).toSize(), QImage::Format_ARGB32_Premultiplied);
    image.fill(canvasColor());
    {
      QPainter p(&image);
      draw(p, QRectF(QPointF(0, 0), image.size()));
    }
    ok = image.save(path);
  }
  for (auto [item, mode] : cached) item->setCacheMode(mode);
  for (QGraphicsItem* i : selected) i->setSelected(true);
  return ok;
}

void GraphView::exportImageWithDialog() {
  QString name = scene_->document()->path().isEmpty()
                     ? QStringLiteral("graph.png")
                     : QFileInfo(scene_->document()->path()).completeBaseName() + ".png";
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export Canvas Image"), name, tr("PNG image (*.png);;SVG drawing (*.svg)"));
  if (!path.isEmpty()) exportImage(path);
}

}  // namespace skygraph::app
