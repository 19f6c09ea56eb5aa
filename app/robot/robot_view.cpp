#include "app/robot/robot_view.h"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QImageWriter>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QToolButton>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <cmath>

namespace skygraph::app {

// Paints the frame letterboxed in its area, the overlay, or the placeholder.
class RobotCanvas : public QWidget {
 public:
  explicit RobotCanvas(RobotView* view) : QWidget(view), view_(view) {
    setObjectName("robotCanvas");
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
    setToolTip(tr("Drag to turn the camera about the robot, wheel to zoom, double-click to reset"));
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    const QPalette& pal = palette();
    p.fillRect(rect(), pal.color(QPalette::Window).darker(108));
    if (view_->shown_.isNull()) {
      QFont f = font();
      f.setPointSizeF(f.pointSizeF() * 1.05);
      p.setFont(f);
      p.setPen(pal.color(QPalette::WindowText));
      const QRect r = rect().adjusted(24, 24, -24, -24);
      p.drawText(r, Qt::AlignCenter | Qt::TextWordWrap, view_->placeholderText());
      return;
    }
    const QSize img = view_->shown_.size();
    const QSize fit = img.scaled(size(), Qt::KeepAspectRatio);
    const QRect target(QPoint((width() - fit.width()) / 2, (height() - fit.height()) / 2), fit);
    p.setRenderHint(QPainter::SmoothPixmapTransform, true);
    p.drawImage(target, view_->shown_);

    const QString text = view_->overlayText();
    QFont f = font();
    f.setPointSizeF(std::max(8.0, f.pointSizeF() * 0.95));
    p.setFont(f);
    const QFontMetrics fm(f);
    const int pad = 6;
    QRect box = fm.boundingRect(QRect(0, 0, std::max(40, target.width() - 4 * pad), 1000),
                                Qt::TextWordWrap, text);
    box.moveTopLeft(target.topLeft() + QPoint(pad + 2, pad + 2));
    const QRect back = box.adjusted(-pad, -pad / 2, pad, pad / 2);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0, 0, 0, 140));
    p.drawRoundedRect(back, 4, 4);
    p.setPen(Qt::white);
    p.drawText(box, Qt::TextWordWrap, text);
  }

  // Drag to orbit about the robot, wheel to zoom, double click for the default view.
  void mousePressEvent(QMouseEvent* e) override {
    if (e->button() == Qt::LeftButton) last_ = e->position();
  }
  void mouseMoveEvent(QMouseEvent* e) override {
    if (!(e->buttons() & Qt::LeftButton)) return;
    const QPointF d = e->position() - last_;
    last_ = e->position();
    view_->orbit(-0.4 * d.x(), 0.3 * d.y());
  }
  void mouseDoubleClickEvent(QMouseEvent*) override { view_->resetCamera(); }
  void wheelEvent(QWheelEvent* e) override {
    view_->zoomBy(std::pow(0.9, e->angleDelta().y() / 120.0));
    e->accept();
  }
  void resizeEvent(QResizeEvent* e) override {
    QWidget::resizeEvent(e);
    view_->fitRenderSize();
  }

 private:
  RobotView* view_;
  QPointF last_;
};

RobotView::RobotView(QWidget* parent) : QWidget(parent) {
  setObjectName("robotView");
  // Live frames only while the view is on screen (showEvent turns them on).
  request_->live.store(false);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);
  auto* bar = new QHBoxLayout;
  info_ = new QLabel(this);
  info_->setObjectName("robotInfo");
  export_ = new QToolButton(this);
  export_->setObjectName("robotExport");
  export_->setText(tr("Export snapshot..."));
  export_->setToolButtonStyle(Qt::ToolButtonTextOnly);
  connect(export_, &QToolButton::clicked, this, &RobotView::exportInteractively);
  bar->addWidget(info_, 1);
  bar->addWidget(export_);
  layout->addLayout(bar);
  canvas_ = new RobotCanvas(this);
  layout->addWidget(canvas_, 1);
  refresh();
}

void RobotView::orbit(double d_azimuth, double d_elevation) {
  request_->azimuth.store(std::fmod(request_->azimuth.load() + d_azimuth, 360.0));
  request_->elevation.store(std::clamp(request_->elevation.load() + d_elevation, -85.0, 85.0));
  Q_EMIT cameraChanged();
}

void RobotView::zoomBy(double factor) {
  request_->zoom.store(std::clamp(request_->zoom.load() * factor, 0.25, 6.0));
  Q_EMIT cameraChanged();
}

void RobotView::resetCamera() {
  const RobotFrameRequest defaults;
  request_->azimuth.store(defaults.azimuth.load());
  request_->elevation.store(defaults.elevation.load());
  request_->zoom.store(defaults.zoom.load());
  Q_EMIT cameraChanged();
}

void RobotView::setFillView(bool on) {
  fill_ = on;
  if (on) fitRenderSize();
}

void RobotView::fitRenderSize() {
  if (!fill_ || !canvas_) return;
  // The frame at the view's size, within what one frame may cost the engine thread.
  QSize s = canvas_->size().boundedTo(QSize(1280, 960));
  if (s.width() < 64 || s.height() < 48) return;
  if (s == renderSize()) return;
  request_->width.store(s.width());
  request_->height.store(s.height());
  Q_EMIT cameraChanged();  // a paused run draws at the new size
}

void RobotView::setRenderSize(const QSize& size) {
  if (size.isEmpty()) return;
  fill_ = false;
  request_->width.store(size.width());
  request_->height.store(size.height());
  refresh();
}

QSize RobotView::renderSize() const { return {request_->width.load(), request_->height.load()}; }

void RobotView::setRobotPresent(bool present) {
  presence_ = present ? Presence::Robot : Presence::NoRobot;
  if (!present) {
    frame_ = RobotFrame{};
    shown_ = QImage();
  }
  error_.clear();
  refresh();
}

void RobotView::clear() {
  presence_ = Presence::Unknown;
  frame_ = RobotFrame{};
  shown_ = QImage();
  error_.clear();
  refresh();
}

void RobotView::setFrame(const RobotFrame& frame) {
  // The sampler may send another live frame now.
  request_->pending_since.store(0);
  if (frame.image.isNull()) return;
  frame_ = frame;
  presence_ = Presence::Robot;
  shown_ = frame.image.convertToFormat(QImage::Format_RGB32);
  error_.clear();
  refresh();
  Q_EMIT frameShown();
}

void RobotView::showRenderError(const QString& message) {
  error_ = message;
  refresh();
}

QString RobotView::placeholderText() const {
  if (hasFrame()) return {};
  switch (presence_) {
    case Presence::NoRobot:
      return tr("This graph has no rendered robot; open graphs/humanoid/stand.json (or another "
                "graph with a simulated robot such as a Humanoid node) and run it to watch the "
                "robot here.");
    case Presence::Robot:
      if (!error_.isEmpty()) return tr("The robot could not be drawn: %1").arg(error_);
      return tr("Waiting for the first frame: run or step the graph, and its robot appears "
                "here.");
    case Presence::Unknown:
      break;
  }
  return tr("The simulated robot of a running graph appears here. This graph has no rendered "
            "robot yet; open graphs/humanoid/stand.json and run it to see one.");
}

QString RobotView::overlayText() const {
  if (!hasFrame()) return {};
  QString t = tr("t = %1 s").arg(frame_.sim_time, 0, 'f', 2);
  if (frame_.episode >= 0) t = tr("episode %1 · %2").arg(frame_.episode).arg(t);
  if (frame_.settled) t += tr(" · end of episode");
  return t;
}

QString RobotView::exportRefusal() const {
  if (hasFrame()) return {};
  switch (presence_) {
    case Presence::NoRobot:
      return tr("Nothing to export: this graph has no rendered robot.");
    case Presence::Robot:
      return tr("Nothing to export yet: run or step the graph to draw its robot.");
    case Presence::Unknown:
      break;
  }
  return tr("Nothing to export: no robot has been drawn; run a graph with a simulated robot "
            "first.");
}

bool RobotView::exportSnapshot(const QString& path, QString* error) const {
  auto fail = [&](const QString& why) {
    if (error) *error = why;
    return false;
  };
  if (const QString why = exportRefusal(); !why.isEmpty()) return fail(why);
  if (path.isEmpty()) return fail(tr("No file name given."));
  QImageWriter writer(path, "png");
  if (!writer.write(frame_.image))
    return fail(tr("Cannot write %1: %2").arg(path, writer.errorString()));
  return true;
}

void RobotView::exportInteractively() {
  if (const QString why = exportRefusal(); !why.isEmpty()) {
    QMessageBox::information(this, tr("Export snapshot"), why);
    return;
  }
  const QString name = frame_.episode >= 0 ? QString("robot-episode-%1.png").arg(frame_.episode)
                                           : QString("robot.png");
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Export robot snapshot"), name, tr("PNG (*.png)"));
  if (path.isEmpty()) return;
  QString err;
  if (!exportSnapshot(path, &err)) QMessageBox::warning(this, tr("Export snapshot"), err);
}

void RobotView::refresh() {
  const QString why = exportRefusal();
  export_->setEnabled(why.isEmpty());
  export_->setToolTip(why.isEmpty() ? tr("Save this frame (%1x%2) as a PNG file.")
                                          .arg(frame_.image.width())
                                          .arg(frame_.image.height())
                                    : why);
  if (hasFrame()) {
    info_->setText(tr("%1x%2, %3 ms per frame")
                       .arg(frame_.image.width())
                       .arg(frame_.image.height())
                       .arg(frame_.render_seconds * 1000, 0, 'f', 1));
  } else if (presence_ == Presence::NoRobot) {
    info_->setText(tr("No robot in this graph"));
  } else {
    info_->setText(tr("No frame yet"));
  }
  canvas_->update();
}

void RobotView::setSeen(bool seen) {
  dock_seen_ = seen;
  request_->live.store(seen && isVisible());
}

void RobotView::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  request_->live.store(dock_seen_);
}

void RobotView::hideEvent(QHideEvent* e) {
  QWidget::hideEvent(e);
  request_->live.store(false);
}

void RobotView::contextMenuEvent(QContextMenuEvent* e) {
  QMenu menu(this);
  QMenu* sizes = menu.addMenu(tr("Frame size"));
  QAction* fill = sizes->addAction(tr("Fill the view"), [this] { setFillView(true); });
  fill->setCheckable(true);
  fill->setChecked(fill_);
  const QSize now = fill_ ? QSize() : renderSize();
  for (const QSize s : {QSize(320, 240), QSize(640, 480), QSize(960, 720), QSize(1280, 960)}) {
    QAction* a = sizes->addAction(tr("%1 x %2").arg(s.width()).arg(s.height()),
                                  [this, s] { setRenderSize(s); });
    a->setCheckable(true);
    a->setChecked(s == now);
  }
  menu.addAction(tr("Reset camera"), this, &RobotView::resetCamera);
  QAction* ex = menu.addAction(tr("Export snapshot..."), this, &RobotView::exportInteractively);
  ex->setEnabled(exportRefusal().isEmpty());
  menu.exec(e->globalPos());
}

}  // namespace skygraph::app
