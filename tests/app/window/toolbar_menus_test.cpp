// The main window's toolbar, menus and shortcuts as a user reaches them: the episode count
// typed into the toolbar, its buttons clicked, F5 pressed, a menu opened on the menu bar and an
// item clicked in it. Each must do what its label says, and only that.
#include <QMenu>
#include <QMenuBar>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <QToolBar>
#include <QToolButton>

#include "app/canvas/graph_view.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"

using namespace skygraph;
using namespace skygraph::app;

class ToolbarMenusTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  std::unique_ptr<MainWindow> w_;

  QToolButton* button(const char* action) {
    auto* bar = w_->findChild<QToolBar*>("runbar");
    auto* a = w_->findChild<QAction*>(action);
    return bar && a ? qobject_cast<QToolButton*>(bar->widgetForAction(a)) : nullptr;
  }
  // Clicks `menu` on the menu bar, then `item` in the menu that opens.
  bool chooseFromMenu(const QString& menu, const QString& item) {
    QMenuBar* bar = w_->menuBar();
    QAction* top = nullptr;
    for (QAction* a : bar->actions())
      if (a->text().remove('&') == menu) top = a;
    if (!top) return false;
    QTest::mouseClick(bar, Qt::LeftButton, {}, bar->actionGeometry(top).center());
    QMenu* open = nullptr;
    if (!QTest::qWaitFor(
            [&] { return (open = qobject_cast<QMenu*>(QApplication::activePopupWidget())); }))
      return false;
    for (QAction* a : open->actions())
      if (a->text().remove('&') == item) {
        QTest::mouseClick(open, Qt::LeftButton, {}, open->actionGeometry(a).center());
        return true;
      }
    return false;
  }

 private slots:
  void initTestCase() { registerAllNodes(registry_); }
  void init() {
    w_ = test::shownWindow(registry_);
    QVERIFY(w_);
    QVERIFY(w_->openFile(QString(SKYGRAPH_SOURCE_DIR) + "/graphs/tutorial/chain_walk.json"));
  }
  void cleanup() { w_.reset(); }

  void theEpisodesTypedIntoTheToolbarAreTheRunsLength() {
    auto* episodes = w_->findChild<QSpinBox*>("episodes");
    QVERIFY(episodes);
    auto type = [&](const char* n) {
      episodes->setFocus(Qt::MouseFocusReason);
      episodes->selectAll();
      QTest::keyClicks(episodes, n);
      QTest::keyClick(episodes, Qt::Key_Return);
    };
    type("3");
    QCOMPARE(episodes->value(), 3);
    QSignalSpy finished(w_->runner(), &RunController::episodeFinished);
    // Run: three episodes, then Finished.
    QTest::mouseClick(button("run"), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 3, 20000);
    QTRY_COMPARE(w_->runner()->state(), RunController::State::Finished);
    QTest::qWait(100);
    QCOMPARE(finished.count(), 3);
    // Reset loads a new run of seven, paused; Step episode runs one episode of it, then it waits;
    // Run does the rest.
    type("7");
    finished.clear();
    QToolButton* reset = button("reset");
    QVERIFY(reset && reset->isEnabled());
    QTest::mouseClick(reset, Qt::LeftButton);
    QToolButton* step = button("stepEpisode");
    QTRY_VERIFY(step && step->isEnabled());
    QTest::mouseClick(step, Qt::LeftButton);
    QTRY_COMPARE(finished.count(), 1);
    QTest::qWait(100);
    QCOMPARE(finished.count(), 1);
    QTest::mouseClick(button("run"), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 7, 20000);
    QTRY_COMPARE(w_->runner()->state(), RunController::State::Finished);
    QTest::qWait(100);
    QCOMPARE(finished.count(), 7);
  }

  void f5RunsAndShiftF5Stops() {
    auto* episodes = w_->findChild<QSpinBox*>("episodes");
    episodes->setValue(100000000);
    QSignalSpy finished(w_->runner(), &RunController::episodeFinished);
    w_->view()->setFocus(Qt::MouseFocusReason);
    QTest::keyClick(w_.get(), Qt::Key_F5);
    QTRY_VERIFY(finished.count() > 3);
    QTest::keyClick(w_.get(), Qt::Key_F5, Qt::ShiftModifier);
    QTRY_VERIFY(w_->runner()->state() != RunController::State::Running);
    const int stopped_at = static_cast<int>(finished.count());
    QTest::qWait(200);
    QVERIFY(finished.count() <= stopped_at + 1);
  }

  void theViewMenusDarkThemeDarkensTheWindowAndLightBringsItBack() {
    QVERIFY(chooseFromMenu("View", "Dark theme"));
    QTRY_VERIFY(w_->palette().color(QPalette::Window).lightness() < 80);
    QVERIFY(w_->palette().color(QPalette::Text).lightness() > 180);
    QVERIFY(chooseFromMenu("View", "Light theme"));
    QTRY_VERIFY(w_->palette().color(QPalette::Window).lightness() > 180);
  }
};

QTEST_MAIN(ToolbarMenusTest)
#include "toolbar_menus_test.moc"
