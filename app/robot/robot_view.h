// The robot view: the latest frame of the running graph's simulated robot (drawn on the engine
// thread by RobotSampler), scaled to the widget with its aspect ratio kept, the simulated time
// and episode over it, and "Export snapshot..." for a PNG of the frame. A graph without a
// rendered robot gets a note on what appears here instead.
#pragma once

#include <QImage>
#include <QSize>
#include <QString>
#include <QWidget>
#include <memory>

#include "app/robot/robot_sampler.h"

class QLabel;
class QToolButton;

namespace skygraph::app {

class RobotView : public QWidget {
  Q_OBJECT

 public:
  // Unknown: nothing has run since the view was cleared; NoRobot: the graph that runs has no
  // module that draws a scene; Robot: it has one.
  enum class Presence { Unknown, NoRobot, Robot };

  explicit RobotView(QWidget* parent = nullptr);

  // What the sampler reads: the frame size asked for, whether the view is on screen.
  std::shared_ptr<RobotFrameRequest> request() const { return request_; }
  void setRenderSize(const QSize& size);  // default 640x480; a fixed size ends fill mode
  // Fill mode (the default): frames are drawn at the view's own size, so they fill the dock.
  void setFillView(bool on);
  bool fillView() const { return fill_; }
  // The camera, orbited by dragging and zoomed by the wheel; a double click resets it.
  void orbit(double d_azimuth, double d_elevation);
  void zoomBy(double factor);
  void resetCamera();
  QSize renderSize() const;
  // Whether the view can be seen: a dock behind another tab is "visible" to Qt but off screen,
  // so the window passes its dock's visibilityChanged here. Live frames only when seen.
  void setSeen(bool seen);
  bool seen() const { return request_->live.load(); }

  // A new run: whether its graph has a robot. Without one the last frame goes.
  void setRobotPresent(bool present);
  Presence presence() const { return presence_; }
  void clear();  // back to Unknown, no frame

  bool hasFrame() const { return !frame_.image.isNull(); }
  const RobotFrame& lastFrame() const { return frame_; }
  QImage frameImage() const { return frame_.image; }
  // The text shown instead of a frame; empty while a frame shows.
  QString placeholderText() const;
  // The time and episode over the frame; empty without a frame.
  QString overlayText() const;
  // The last render error, if the latest attempt failed; cleared by the next frame.
  QString renderError() const { return error_; }

  // Why a snapshot cannot be exported now; empty when it can.
  QString exportRefusal() const;
  // Writes the last frame, at the size it was rendered, as PNG. On failure returns false and,
  // with `error`, says why (no frame yet, the graph has no robot, the file cannot be written).
  bool exportSnapshot(const QString& path, QString* error = nullptr) const;
  QToolButton* exportButton() const { return export_; }

  QSize sizeHint() const override { return {520, 440}; }
  QSize minimumSizeHint() const override { return {200, 170}; }

 public slots:
  void setFrame(const skygraph::app::RobotFrame& frame);
  void showRenderError(const QString& message);

 signals:
  void frameShown();
  // The user turned or zoomed the camera: a paused run should draw its frame again.
  void cameraChanged();

 protected:
  void showEvent(QShowEvent* e) override;
  void hideEvent(QHideEvent* e) override;
  void contextMenuEvent(QContextMenuEvent* e) override;

 private:
  friend class RobotCanvas;
  void refresh();
  void fitRenderSize();
  void exportInteractively();

  std::shared_ptr<RobotFrameRequest> request_ = std::make_shared<RobotFrameRequest>();
  Presence presence_ = Presence::Unknown;
  RobotFrame frame_;
  QImage shown_;  // frame_.image in a format that paints fast
  QString error_;
  QWidget* canvas_ = nullptr;
  QLabel* info_ = nullptr;
  QToolButton* export_ = nullptr;
  bool dock_seen_ = true;
  bool fill_ = true;
};

}  // namespace skygraph::app
