// The canvas the canvas suites drive: a document, its undo stack, the scene and a shown view,
// made anew for each test, with the gestures those tests share. Test classes derive from it and
// call openCanvas() in init() and closeCanvas() in cleanup().
#pragma once

#include <QObject>
#include <QTest>
#include <QUndoStack>
#include <algorithm>
#include <memory>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/port_item.h"
#include "app/document/commands.h"
#include "app/document/graph_document.h"

namespace skygraph::test {

class CanvasFixture : public QObject {
 protected:
  bool openCanvas() {
    doc_ = std::make_unique<app::GraphDocument>(registry_);
    undo_ = std::make_unique<QUndoStack>();
    scene_ = std::make_unique<app::GraphScene>(doc_.get(), undo_.get());
    view_ = std::make_unique<app::GraphView>(scene_.get());
    view_->resize(1000, 700);
    view_->show();
    return QTest::qWaitForWindowExposed(view_.get());
  }
  void closeCanvas() {
    view_.reset();
    scene_.reset();
    undo_.reset();
    doc_.reset();
  }

  void addNode(const QString& id, const QString& type, QPointF pos) {
    undo_->push(new app::AddItemsCommand(doc_.get(), {app::DocNode{id, type, Json::object(), pos}},
                                         {}, "add"));
  }
  void link(const QString& from, const QString& to) {
    undo_->push(new app::AddLinkCommand(doc_.get(), app::DocLink{from, to}));
  }
  QPoint viewPos(const QPointF& scene_pos) const { return view_->mapFromScene(scene_pos); }
  QPoint portPos(const QString& label) const {
    app::PortItem* p = scene_->portItem(label);
    if (!p) qFatal("no port item %s", qPrintable(label));
    return viewPos(p->anchor());
  }
  // A left-button drag on the canvas, through a midpoint as a hand moves.
  void drag(const QPoint& from, const QPoint& to) {
    QWidget* vp = view_->viewport();
    QTest::mousePress(vp, Qt::LeftButton, {}, from);
    QTest::mouseMove(vp, (from + to) / 2);
    QTest::mouseMove(vp, to);
    QTest::mouseRelease(vp, Qt::LeftButton, {}, to);
  }
  bool hasLink(const QString& from, const QString& to) const {
    const app::DocLink l{from, to};
    return std::find(doc_->links().begin(), doc_->links().end(), l) != doc_->links().end();
  }

  NodeRegistry registry_;
  std::unique_ptr<app::GraphDocument> doc_;
  std::unique_ptr<QUndoStack> undo_;
  std::unique_ptr<app::GraphScene> scene_;
  std::unique_ptr<app::GraphView> view_;
};

}  // namespace skygraph::test
