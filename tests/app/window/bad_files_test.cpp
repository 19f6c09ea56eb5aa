// Files a user should not have, opened in the window: each opens with its problems listed or is
// refused with the reason and its place, and the window goes on (never a crash or a hang).
#include <QFile>
#include <QListWidget>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include "app/canvas/graph_scene.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"

using namespace skygraph;
using namespace skygraph::app;

class BadFilesTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  QTemporaryDir dir_;
  std::unique_ptr<MainWindow> w_;

  QString write(const QString& name, const QByteArray& text) {
    const QString path = dir_.filePath(name);
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly)) return {};
    f.write(text);
    return path;
  }
  QString problems() const {
    QStringList t;
    for (int i = 0; i < w_->problemsList()->count(); ++i) t << w_->problemsList()->item(i)->text();
    return t.join('\n');
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    registerAllNodes(registry_);
  }
  void init() {
    w_ = test::shownWindow(registry_);
    QVERIFY(w_);
    QVERIFY(w_->openFile(QString(SKYGRAPH_SOURCE_DIR) + "/graphs/tutorial/chain_walk.json"));
  }
  void cleanup() { w_.reset(); }

  // Each of these aborted the app (an uncaught exception) where the CLI exits 2.
  void wrongShapesAreRefusedWithTheirPlace_data() {
    QTest::addColumn<QByteArray>("text");
    QTest::addColumn<QString>("where");
    QTest::newRow("numeric id")
        << QByteArray("{\"skygraph\":1,\"nodes\":[\n{\"id\":5,\"type\":\"EpisodeLoop\"}]}")
        << ":2:";
    QTest::newRow("type a list")
        << QByteArray("{\"skygraph\":1,\"nodes\":[\n{\"id\":\"a\",\"type\":[1]}]}") << ":2:";
    QTest::newRow("numeric name") << QByteArray("{\"skygraph\":1,\n\"name\":3}") << ":2:";
    QTest::newRow("list description")
        << QByteArray("{\"skygraph\":1,\n\"description\":[]}") << ":2:";
    QTest::newRow("nodes a string") << QByteArray("{\"skygraph\":1,\n\"nodes\":\"oops\"}") << ":2:";
    QTest::newRow("a node a list") << QByteArray("{\"skygraph\":1,\"nodes\":[\n[1,2]]}") << ":2:";
    QTest::newRow("params a list") << QByteArray(
                                          "{\"skygraph\":1,\"nodes\":[{\"id\":\"a\",\"type\":"
                                          "\"EpisodeLoop\",\n\"params\":[1,2]}]}")
                                   << ":2:";
    QTest::newRow("numeric help")
        << QByteArray("{\"skygraph\":1,\"params\":{\"n\":{\"value\":1,\n\"help\":7}}}") << ":2:";
    QTest::newRow("composite description")
        << QByteArray("{\"skygraph\":1,\"composites\":{\"C\":{\n\"description\":1}}}") << ":2:";
    QTest::newRow("inner numeric id")
        << QByteArray(
               "{\"skygraph\":1,\"composites\":{\"C\":{\"nodes\":[\n{\"id\":1,\"type\":\"X\"}]}}}")
        << ":2:";
    QTest::newRow("exported port [5]")
        << QByteArray("{\"skygraph\":1,\"composites\":{\"C\":{\"ports\":{\n\"p\":[5]}}}}") << ":2:";
    QTest::newRow("a list") << QByteArray("[1, 2]") << ":1:";
  }
  void wrongShapesAreRefusedWithTheirPlace() {
    QFETCH(QByteArray, text);
    QFETCH(QString, where);
    const QString path = write("shape.json", text);
    const QString before = problems();
    QVERIFY(!w_->openFile(path));
    QVERIFY2(w_->lastError().startsWith(path + where), qPrintable(w_->lastError()));
    QVERIFY(w_->document()->path().endsWith("chain_walk.json"));
    QCOMPARE(problems(), before);
  }

  void aMissingLibraryCompositeOpensWithItsProblem() {
    const QString path = write("lib.json", R"({"skygraph": 1, "composites": {"Lib": "missing.json"},
      "nodes": [{"id": "loop", "type": "EpisodeLoop"}, {"id": "c", "type": "Lib"}], "links": []})");
    QVERIFY(w_->openFile(path));
    QVERIFY2(problems().contains("missing.json"), qPrintable(problems()));
    QVERIFY(w_->scene()->nodeItem("c"));
  }

  void aCompositeThatIncludesItselfOpensWithItsProblem() {
    const QString path = write("self.json", R"({"skygraph": 1,
      "composites": {"Self": {"nodes": [{"id": "inner", "type": "Self"}], "links": []}},
      "nodes": [{"id": "loop", "type": "EpisodeLoop"}, {"id": "s", "type": "Self"}], "links": []})");
    QVERIFY(w_->openFile(path));
    QVERIFY2(problems().contains("Self"), qPrintable(problems()));
    QVERIFY(w_->scene()->nodeItem("s"));
    QCOMPARE(w_->openComposite("s"), QString());  // its editor opens, and the window goes on
  }

  void tenThousandNodesOpen() {
    Json doc = {
        {"skygraph", 1}, {"name", "big"}, {"nodes", Json::array()}, {"links", Json::array()}};
    doc["nodes"].push_back({{"id", "loop"}, {"type", "EpisodeLoop"}});
    for (int i = 1; i < 10000; ++i)
      doc["nodes"].push_back({{"id", "r" + std::to_string(i)}, {"type", "Repeater"}});
    for (int i = 1; i + 1 < 10000; ++i)
      doc["links"].push_back({{"from", "r" + std::to_string(i) + ".step"},
                              {"to", "r" + std::to_string(i + 1) + ".run"}});
    const QString path = write("big.json", QByteArray::fromStdString(doc.dump()));
    QVERIFY(w_->openFile(path));  // how fast: bench_canvas
    QCOMPARE(static_cast<int>(w_->document()->nodes().size()), 10000);
    QVERIFY(w_->scene()->nodeItem("r9999"));
  }

  void aBinaryFileIsRefused() {
    const QString path = write("noise.json", QByteArray("\x89PNG\r\n\x1a\n\0\0\0", 11));
    QVERIFY(!w_->openFile(path));
    QVERIFY2(w_->lastError().contains("noise.json"), qPrintable(w_->lastError()));
  }
};

QTEST_MAIN(BadFilesTest)
#include "bad_files_test.moc"
