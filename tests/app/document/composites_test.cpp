// Grouping a selection into a composite and ungrouping it again, on real shipped graphs.
#include <QTest>
#include <QUndoStack>

#include "app/document/commands.h"
#include "app/document/composites.h"
#include "app/document/graph_document.h"
#include "app/window/composite_editor.h"
#include "engine/file/graph_file.h"
#include "nodes/register_all.h"

using namespace skygraph;
using namespace skygraph::app;

class CompositesTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }

 private slots:
  void initTestCase() { registerAllNodes(registry_); }

  void groupedGraphStillLoadsInTheEngine() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/maze2d/dcob.json")), QString());
    const Json before = doc.toJson();
    QString err;
    const auto after = groupNodes(before, {"bf", "q", "learner"}, "Agent", "agent", &err);
    QVERIFY2(after.has_value(), qPrintable(err));
    QUndoStack undo;
    undo.push(new ReplaceDocumentCommand(&doc, before, *after, "group"));
    QCOMPARE(static_cast<int>(doc.nodes().size()), 4);  // loop, maze, dcob, agent
    QVERIFY(doc.node("agent"));
    QCOMPARE(doc.node("agent")->type, QString("Agent"));
    QVERIFY(doc.isDirty());
    // The composite's own ports are known, so links to it are checked like any other.
    const NodeType* t = doc.nodeType("Agent");
    QVERIFY(t);
    QVERIFY(t->port("bf_state") && t->port("learner_action"));
    QVERIFY(t->param("alpha0") && t->param("tau0"));  // the $params the grouped nodes used
    const Problems problems = doc.validate();
    QVERIFY2(problems.empty(), problems.empty() ? "" : problems.front().format().c_str());
    // And the engine builds the same modules, now named agent/...
    LoadResult r = loadGraphText(doc.toJson().dump(), "grouped", ".", registry_);
    QVERIFY(r.ok());
    QVERIFY(r.graph->find("agent/learner"));
    QCOMPARE(static_cast<int>(r.graph->links().size()), 20);
    undo.undo();
    QCOMPARE(QString::fromStdString(doc.toJson().dump()), QString::fromStdString(before.dump()));
  }

  void ungroupRestoresAnEquivalentFlatGraph() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/tutorial/chain_walk.json")), QString());
    QString err;
    const auto grouped = groupNodes(doc.toJson(), {"walk"}, "World", "world", &err);
    QVERIFY2(grouped.has_value(), qPrintable(err));
    doc.replace(*grouped);
    QVERIFY(doc.validate().empty());
    const auto flat = ungroupNode(doc.toJson(), "world", doc.compositeDefinition("World"), &err);
    QVERIFY2(flat.has_value(), qPrintable(err));
    doc.replace(*flat);
    QVERIFY(doc.node("world_walk"));
    QVERIFY(!doc.node("world"));
    QCOMPARE(static_cast<int>(doc.links().size()), 9);
    const Problems problems = doc.validate();
    QVERIFY2(problems.empty(), problems.empty() ? "" : problems.front().format().c_str());
    // The instance's parameter ($slip of the graph) went back into the node.
    QVERIFY(doc.node("world_walk")->params["slip"] == Json("$slip"));
  }

  void editingInsideWritesTheDefinitionBackAsOneUndoStep() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/maze2d/dcob.json")), QString());
    QString err;
    doc.replace(*groupNodes(doc.toJson(), {"bf", "q", "learner"}, "Agent", "agent", &err));
    QUndoStack undo;
    const Json before = doc.toJson();
    CompositeEditor editor(&doc, &undo, "Agent");
    QCOMPARE(static_cast<int>(editor.document()->nodes().size()), 3);
    editor.undoStack()->push(new SetParamCommand(editor.document(), "learner", "gamma", Json(0.5)));
    editor.undoStack()->push(new AddItemsCommand(editor.document(), {{"steps", "Counter", Json::object(), {}}},
                                                 {{"learner.action", "steps.tick"}}, "add"));
    editor.apply();
    QCOMPARE(undo.count(), 1);
    const Json def = doc.compositeDefinition("Agent");
    bool found = false;
    for (const Json& n : def["nodes"])
      if (n["id"] == "learner") found = n["params"]["gamma"] == Json(0.5);
    QVERIFY(found);
    QCOMPARE(static_cast<int>(def["nodes"].size()), 4);
    QVERIFY(!def.contains("composites"));  // the graph's other composites stay in the graph
    QVERIFY(doc.validate().empty());
    undo.undo();
    QCOMPARE(QString::fromStdString(doc.toJson().dump()), QString::fromStdString(before.dump()));
  }

  void theEpisodeLoopCannotBeGrouped() {
    GraphDocument doc(registry_);
    QCOMPARE(doc.load(source("graphs/tutorial/chain_walk.json")), QString());
    QString err;
    QVERIFY(!groupNodes(doc.toJson(), {"loop", "walk"}, "X", "x", &err));
    QVERIFY(err.contains("EpisodeLoop"));
    QVERIFY(!groupNodes(doc.toJson(), {}, "X", "x", &err));
  }
};

QTEST_MAIN(CompositesTest)
#include "composites_test.moc"
