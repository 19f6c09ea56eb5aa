// The document model and its commands, without any widget.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include "app/document/commands.h"
#include "app/document/graph_document.h"
#include "engine/run/atomic_file.h"
#include "nodes/register_all.h"

using namespace skygraph;
using namespace skygraph::app;

class DocumentTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }

 private slots:
  void initTestCase() { registerAllNodes(registry_); }

  void loadsAShippedGraphWithoutProblems() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/maze2d/dcob.json")), QString());
    QCOMPARE(static_cast<int>(doc.nodes().size()), 6);
    QCOMPARE(static_cast<int>(doc.links().size()), 20);
    QVERIFY(doc.validate().empty());
    QCOMPARE(doc.name(), QString("Maze2D with DCOB"));
  }

  void saveLoadRoundTripKeepsTheMeaning() {
    // Saving adds only layout to "ui"; every other key reads back as it was.
    GraphDocument doc(registry_);
    const QString file = source("graphs/maze2d/wf_dcob.json");
    QCOMPARE(doc.load(file), QString());
    QTemporaryDir dir;
    const QString out = dir.filePath("saved.json");
    QCOMPARE(doc.save(out), QString());
    std::string a, b;
    QVERIFY(readWholeFile(file.toStdString(), a));
    QVERIFY(readWholeFile(out.toStdString(), b));
    Json original = Json::parse(a), saved = Json::parse(b);
    saved.erase("ui");
    original.erase("ui");
    QCOMPARE(QString::fromStdString(saved.dump()), QString::fromStdString(original.dump()));
    GraphDocument again(registry_);
    QCOMPARE(again.load(out), QString());
    QCOMPARE(QString::fromStdString(again.toJson().dump()), QString::fromStdString(doc.toJson().dump()));
  }

  void undoEmitsTheSameChangesAsTheEdit() {
    GraphDocument doc(registry_);
    doc.clear();
    QUndoStack undo;
    QSignalSpy added(&doc, &GraphDocument::nodeAdded), removed(&doc, &GraphDocument::nodeRemoved);
    QSignalSpy links_added(&doc, &GraphDocument::linkAdded), links_removed(&doc, &GraphDocument::linkRemoved);
    undo.push(new AddItemsCommand(&doc, {{"loop", "EpisodeLoop", Json::object(), {}},
                                         {"walk", "ChainWalk", Json::object(), {200, 0}}},
                                  {}, "add"));
    undo.push(new AddLinkCommand(&doc, {"loop.episode_start", "walk.episode_start"}));
    QCOMPARE(added.count(), 2);
    QCOMPARE(links_added.count(), 1);
    undo.undo();
    QCOMPARE(links_removed.count(), 1);
    QCOMPARE(links_removed.last().at(0).value<DocLink>().from, QString("loop.episode_start"));
    undo.undo();
    QCOMPARE(removed.count(), 2);
    QVERIFY(doc.nodes().empty());
    undo.redo();
    undo.redo();
    QCOMPARE(static_cast<int>(doc.links().size()), 1);
  }

  void removeRestoresNodesAndLinksInTheirPlaces() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/tutorial/chain_walk.json")), QString());
    const Json before = doc.toJson();
    QUndoStack undo;
    undo.push(new RemoveItemsCommand(&doc, {"walk"}, {}));
    QVERIFY(!doc.node("walk"));
    for (const DocLink& l : doc.links()) QVERIFY(!l.from.startsWith("walk.") && !l.to.startsWith("walk."));
    undo.undo();
    QCOMPARE(QString::fromStdString(doc.toJson().dump()), QString::fromStdString(before.dump()));
  }

  void parameterEditsAreUndoable() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/tutorial/chain_walk.json")), QString());
    QUndoStack undo;
    QSignalSpy changed(&doc, &GraphDocument::paramChanged);
    undo.push(new SetParamCommand(&doc, "learner", "gamma", Json(0.5)));
    QVERIFY(doc.node("learner")->params["gamma"] == Json(0.5));
    undo.undo();
    QVERIFY(doc.node("learner")->params["gamma"] == Json(0.95));
    QCOMPARE(changed.count(), 2);
    undo.push(new SetGraphParamCommand(&doc, "slip", Json(0.3)));
    QVERIFY(doc.graphParams()["slip"]["value"] == Json(0.3));
    undo.undo();
    QVERIFY(doc.graphParams()["slip"]["value"] == Json(0.1));
  }

  void consecutiveMovesMerge() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/tutorial/chain_walk.json")), QString());
    QUndoStack undo;
    const QPointF start = doc.node("walk")->pos;
    undo.push(new MoveNodesCommand(&doc, {"walk"}, {start}, {start + QPointF(10, 0)}));
    undo.push(new MoveNodesCommand(&doc, {"walk"}, {start + QPointF(10, 0)}, {start + QPointF(20, 5)}));
    QCOMPARE(undo.count(), 1);
    undo.undo();
    QCOMPARE(doc.node("walk")->pos, start);
  }

  void checkLinkIsTheEnginesRule() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/tutorial/chain_walk.json")), QString());
    const auto refused = doc.checkLink("walk.reward", "learner.state");
    QVERIFY(refused);
    QVERIFY2(refused->contains("real") && refused->contains("int"), qPrintable(*refused));
    const auto twice = doc.checkLink("walk.state", "learner.state");
    QVERIFY(twice);  // linked already
    doc.removeLink({"walk.state", "learner.state"});
    QVERIFY(!doc.checkLink("walk.state", "learner.state"));
  }

  void aFileWithProblemsOpensAndListsThem() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("tests/engine/bad_graphs/several_problems.json")), QString());
    QCOMPARE(static_cast<int>(doc.validate().size()), 7);
    QVERIFY(!doc.load(source("tests/engine/bad_graphs/json_missing_comma.json")).isEmpty());
  }
};

QTEST_MAIN(DocumentTest)
#include "document_test.moc"
