// What a teacher uses in front of a class: the start page, node help on F1, the demo speeds and
// presentation mode, driven through the window's widgets.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QListWidget>
#include <QStackedWidget>
#include <QStandardPaths>
#include <QTest>
#include <QTextBrowser>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/node_item.h"
#include "app/window/main_window.h"
#include "app/window/start_page.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"

using namespace skygraph;
using namespace skygraph::app;

class TeachingTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  std::unique_ptr<MainWindow> w_;
  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    registerAllNodes(registry_);
  }
  void init() {
    w_ = test::shownWindow(registry_);
    QVERIFY(w_);
  }
  void cleanup() {
    w_->setPresentation(false);
    w_.reset();
  }

  void theStartPageListsTheTutorialFirstAndOpensWhatIsClicked() {
    w_->showStartPage();
    QVERIFY(w_->startPageShown());
    const QStringList shipped = w_->startPage()->shippedGraphs();
    QVERIFY(shipped.size() >= 40);
    QVERIFY2(shipped.front().contains("/graphs/tutorial/"), qPrintable(shipped.front()));
    auto lists = w_->startPage()->findChildren<QListWidget*>("startTask");
    QVERIFY(!lists.isEmpty());
    QListWidget* tutorials = lists.front();
    QListWidgetItem* item = tutorials->item(0);
    QVERIFY(item->toolTip().contains(QString::fromStdString("Q-learning")) ||
            item->toolTip().contains("maze"));  // the description is there to read
    QTRY_VERIFY(w_->startPage()->thumbnailsDone() > 0);
    const QString file = item->data(Qt::UserRole).toString();
    QTest::mouseClick(tutorials->viewport(), Qt::LeftButton, Qt::NoModifier,
                      tutorials->visualItemRect(item).center());
    QVERIFY(!w_->startPageShown());
    QCOMPARE(w_->document()->path(), file);
  }

  void aThumbnailShowsTheGraphsNodes() {
    const QImage img =
        StartPage::thumbnail(registry_, source("graphs/maze2d/dcob.json"), QSize(200, 120));
    QSet<QRgb> colors;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) colors.insert(img.pixel(x, y));
    QVERIFY2(colors.size() > 20, qPrintable(QString::number(colors.size())));
  }

  void f1ShowsTheSelectedNodesHelp() {
    QVERIFY(w_->openFile(source("graphs/tutorial/maze2d_radial.json")));
    w_->scene()->nodeItem("learner")->setSelected(true);
    auto* help = w_->findChild<QAction*>("nodeHelp");
    QVERIFY(help);
    help->trigger();
    const QString text = w_->helpText()->toPlainText();
    QVERIFY(text.contains("QLambda"));
    QVERIFY(text.contains("gamma"));
    QVERIFY(text.contains("Discount factor per action."));
    QVERIFY(w_->helpText()->isVisible());
  }

  void demoSpeedsReachTheRun() {
    auto* speed = w_->findChild<QComboBox*>("speed");
    QVERIFY(speed);
    QStringList items;
    for (int i = 0; i < speed->count(); ++i) items << speed->itemText(i);
    for (const char* s :
         {"0.1x", "0.25x", "0.5x", "1x (real time)", "2x", "5x", "10x", "As fast as possible"})
      QVERIFY2(items.contains(s), s);
    speed->setCurrentIndex(items.indexOf("0.25x"));
    QCOMPARE(w_->runner()->speed(), 0.25);
    // At a quarter of real time a 0.01 s step takes 40 ms: five episodes of the chain walk
    // (steps of 0.1 s) cannot be done in 0.3 s.
    QVERIFY(w_->openFile(source("graphs/tutorial/chain_walk.json")));
    QVERIFY(w_->startRun(5));
    QTest::qWait(300);
    QVERIFY(w_->runner()->state() == RunController::State::Running);
    speed->setCurrentIndex(items.indexOf("As fast as possible"));
    QCOMPARE(w_->runner()->speed(), 0.0);
    QTRY_COMPARE_WITH_TIMEOUT(w_->runner()->state(), RunController::State::Finished, 20000);
  }

  void presentationScalesTheFonts() {
    const double before = QApplication::font().pointSizeF();
    auto* present = w_->findChild<QAction*>("presentation");
    QVERIFY(present);
    present->trigger();
    QVERIFY(w_->presentation());
    QVERIFY(QApplication::font().pointSizeF() >= 1.5 * before - 0.01);
    QCOMPARE(w_->view()->presentationScale(), MainWindow::kPresentationScale);
    present->trigger();
    QCOMPARE(QApplication::font().pointSizeF(), before);
  }
};

QTEST_MAIN(TeachingTest)
#include "teaching_test.moc"
