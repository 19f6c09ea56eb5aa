// The page the workbench opens on: recent files, and the shipped graphs by task with their
// descriptions and a picture of each, the tutorial first. A click opens a graph.
#pragma once

#include <QHash>
#include <QStringList>
#include <QWidget>

#include "engine/core/registry.h"

class QLabel;
class QListWidget;
class QListWidgetItem;
class QVBoxLayout;

namespace skygraph::app {

class StartPage : public QWidget {
  Q_OBJECT

 public:
  StartPage(const NodeRegistry& registry, const QString& graphs_dir, QWidget* parent = nullptr);

  void setRecentFiles(const QStringList& files);
  // The shipped graphs as listed, in order (for tests).
  QStringList shippedGraphs() const;
  // How many pictures are drawn so far; they are made a few at a time while the page shows.
  int thumbnailsDone() const { return thumbnails_done_; }

  // A picture of a graph's canvas: its nodes and links as the canvas draws them.
  static QImage thumbnail(const NodeRegistry& registry, const QString& path, const QSize& size);

 signals:
  void openRequested(const QString& path);
  void newRequested();
  void openDialogRequested();

 protected:
  void showEvent(QShowEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  struct Task {
    QString title;
    QString folder;  // under the graphs folder
  };
  void addTask(QVBoxLayout* into, const QString& title, const QStringList& files);
  void drawNextThumbnails();
  void fitListHeights();

  const NodeRegistry& registry_;
  QString graphs_dir_;
  QListWidget* recent_ = nullptr;
  QLabel* recent_label_ = nullptr;
  std::vector<QListWidget*> lists_;
  QStringList shipped_;
  int thumbnails_done_ = 0;
};

}  // namespace skygraph::app
