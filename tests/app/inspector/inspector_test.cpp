// The Inspector as a user drives it: type into every kind of editor and commit it every way
// (Enter, Tab, focus loss, spin arrows, the wheel), then undo and redo. The first of these
// crashed the app: the commit rebuilt the Inspector under the editor still handling its key.
#include "app/inspector/inspector.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTest>
#include <QUndoStack>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/node_item.h"
#include "app/window/main_window.h"
#include "nodes/register_all.h"
#include "tests/support/app_window.h"

using namespace skygraph;
// QCOMPARE would look for conversions of a JSON value to every type QTest compares.
#define QVERIFY_JSON(actual, expected)                                                        \
  QVERIFY2((actual) == (expected), qPrintable(QString::fromStdString((actual).dump()) + " " + \
                                              w_->inspector()->errorText()))
using namespace skygraph::app;

class InspectorTest : public QObject {
  Q_OBJECT

  NodeRegistry registry_;
  std::unique_ptr<MainWindow> w_;

  QString source(const char* rel) { return QString(SKYGRAPH_SOURCE_DIR) + "/" + rel; }
  Json param(const char* node, const char* name) {
    const DocNode* n = w_->document()->node(node);
    return n && n->params.contains(name) ? n->params[name] : Json();
  }
  // Selects `id` on the canvas as a click would, and waits for the Inspector to show it.
  void select(const QString& id) {
    w_->scene()->clearSelection();
    w_->scene()->nodeItem(id)->setSelected(true);
    QTRY_COMPARE(w_->inspector()->shownNode(), id);
  }
  template <class T>
  T* editor(const char* name) {
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
    QCoreApplication::processEvents();
    auto* e = qobject_cast<T*>(w_->inspector()->editor(name));
    if (e) {
      e->setFocus(Qt::MouseFocusReason);
      QCoreApplication::processEvents();
    }
    return e;
  }
  void undo() { QTest::keyClick(w_->view()->viewport(), Qt::Key_Z, Qt::ControlModifier); }
  void redo() {
    QTest::keyClick(w_->view()->viewport(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    registerAllNodes(registry_);
  }

  void init() {
    w_ = test::shownWindow(registry_);
    QVERIFY(w_);
    QVERIFY(w_->openFile(source("graphs/tutorial/maze2d_radial.json")));
  }

  void cleanup() { w_.reset(); }

  // The crash as reported: select radial, type 8 into directions (a "$directions" reference),
  // press Enter.
  void typingANumberOverAReferenceAndEnter() {
    select("radial");
    auto* e = editor<QLineEdit>("directions");
    QVERIFY(e);
    QCOMPARE(e->text(), QString("$directions"));
    e->selectAll();
    QTest::keyClicks(e, "8");
    QTest::keyClick(e, Qt::Key_Return);
    QVERIFY_JSON(param("radial", "directions"), Json(8));
    // A number now: the editor becomes a spin box, from the event loop.
    auto* s = editor<QSpinBox>("directions");
    QVERIFY(s);
    QCOMPARE(s->value(), 8);
    undo();
    QVERIFY_JSON(param("radial", "directions"), Json("$directions"));
    QTRY_VERIFY(editor<QLineEdit>("directions"));
    QCOMPARE(editor<QLineEdit>("directions")->text(), QString("$directions"));
    redo();
    QVERIFY_JSON(param("radial", "directions"), Json(8));
  }

  void anIntCommittedWithEnterTabFocusLossArrowsAndWheel() {
    select("maze");
    auto* s = editor<QSpinBox>("layout");
    QVERIFY(s);
    s->selectAll();
    QTest::keyClicks(s, "2");
    QTest::keyClick(s, Qt::Key_Return);
    QVERIFY_JSON(param("maze", "layout"), Json(2));
    QCOMPARE(editor<QSpinBox>("layout"), s);  // the same editor, updated in place, focus kept
    QVERIFY(s->hasFocus());

    s->selectAll();
    QTest::keyClicks(s, "3");
    QTest::keyClick(s, Qt::Key_Tab);
    QVERIFY_JSON(param("maze", "layout"), Json(3));

    s = editor<QSpinBox>("layout");
    s->selectAll();
    QTest::keyClicks(s, "4");
    w_->view()->setFocus(Qt::MouseFocusReason);  // the user clicks the canvas
    QVERIFY_JSON(param("maze", "layout"), Json(4));

    s = editor<QSpinBox>("layout");
    QTest::keyClick(s, Qt::Key_Down);
    QVERIFY_JSON(param("maze", "layout"), Json(3));

    QWheelEvent up(QPointF(5, 5), s->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, 120),
                   Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(s, &up);
    QVERIFY_JSON(param("maze", "layout"), Json(4));

    // Scrolling the Inspector over a field the user did not click changes nothing.
    w_->view()->setFocus();
    QCoreApplication::processEvents();
    QWheelEvent over(QPointF(5, 5), s->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, 120),
                     Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(s, &over);
    QVERIFY_JSON(param("maze", "layout"), Json(4));

    for (int k = 0; k < 5; ++k) undo();
    QVERIFY_JSON(param("maze", "layout"), Json(0));
    QCOMPARE(editor<QSpinBox>("layout")->value(), 0);
    for (int k = 0; k < 5; ++k) redo();
    QVERIFY_JSON(param("maze", "layout"), Json(4));
    QCOMPARE(editor<QSpinBox>("layout")->value(), 4);
  }

  void aRealWithEnterAndAnOutOfRangeValue() {
    select("learner");
    auto* s = editor<QDoubleSpinBox>("gamma");
    QVERIFY(s);
    s->selectAll();
    QTest::keyClicks(s, "0.75");
    QTest::keyClick(s, Qt::Key_Return);
    QVERIFY_JSON(param("learner", "gamma"), Json(0.75));
    s->selectAll();
    QTest::keyClicks(s, "7");  // out of [0, 1]: the spin box does not take it
    QTest::keyClick(s, Qt::Key_Return);
    QVERIFY_JSON(param("learner", "gamma"), Json(0.75));
    undo();
    QVERIFY(param("learner", "gamma").is_null());  // back to the default, unset
    QCOMPARE(editor<QDoubleSpinBox>("gamma")->value(), 0.9);
  }

  void aCheckboxTickedByMouseAndSpace() {
    select("maze");
    auto* c = editor<QCheckBox>("windless");
    QVERIFY(c);
    QTest::mouseClick(c, Qt::LeftButton, Qt::NoModifier, QPoint(6, c->height() / 2));
    QVERIFY_JSON(param("maze", "windless"), Json(true));
    c = editor<QCheckBox>("windless");
    QTest::keyClick(c, Qt::Key_Space);
    QVERIFY_JSON(param("maze", "windless"), Json(false));
    undo();
    undo();
    QVERIFY(param("maze", "windless").is_null());
    QVERIFY(!editor<QCheckBox>("windless")->isChecked());
  }

  void aChoiceByKeyboard() {
    select("learner");
    auto* c = editor<QComboBox>("trace");
    QVERIFY(c);
    const QString before = c->currentText();
    QTest::keyClick(c, Qt::Key_Down);
    QVERIFY(param("learner", "trace").is_string());
    QVERIFY(QString::fromStdString(param("learner", "trace").get<std::string>()) != before);
    undo();
    QVERIFY(param("learner", "trace").is_null());
    QCOMPARE(editor<QComboBox>("trace")->currentText(), before);
  }

  void textVectorAndReferenceEditors() {
    select("bf");
    auto* v = editor<QLineEdit>("min");
    QVERIFY(v);
    v->selectAll();
    QTest::keyClicks(v, "[-1.2, -1.2]");
    QTest::keyClick(v, Qt::Key_Return);
    QVERIFY_JSON(param("bf", "min"), Json::parse("[-1.2, -1.2]"));
    // A vector of the wrong kind is refused with a message, and nothing changes.
    v = editor<QLineEdit>("min");
    v->selectAll();
    QTest::keyClicks(v, "oops");
    QTest::keyClick(v, Qt::Key_Tab);
    QVERIFY_JSON(param("bf", "min"), Json::parse("[-1.2, -1.2]"));
    QVERIFY(w_->inspector()->errorText().contains("bf.min"));

    select("maze");
    auto* r = editor<QLineEdit>("max_time");
    QVERIFY(r);
    QCOMPARE(r->text(), QString("$max_time"));
    r->selectAll();
    QTest::keyClicks(r, "$nope");
    QTest::keyClick(r, Qt::Key_Return);
    QVERIFY_JSON(param("maze", "max_time"), Json("$max_time"));
    QVERIFY(w_->inspector()->errorText().contains("nope"));
    r = editor<QLineEdit>("max_time");
    r->selectAll();
    QTest::keyClicks(r, "20");
    QTest::keyClick(r, Qt::Key_Return);
    QVERIFY_JSON(param("maze", "max_time"), Json(20));
    QTRY_VERIFY(editor<QDoubleSpinBox>("max_time"));
    undo();
    QVERIFY_JSON(param("maze", "max_time"), Json("$max_time"));
  }

  // Typed into one node, then a click on another: the value goes to the node it was typed for.
  void anEditCommittedByFocusLossGoesToItsOwnNode() {
    select("learner");
    auto* s = editor<QDoubleSpinBox>("gamma");
    s->selectAll();
    QTest::keyClicks(s, "0.5");
    w_->view()->setFocus(Qt::MouseFocusReason);
    select("maze");
    QVERIFY_JSON(param("learner", "gamma"), Json(0.5));
    QVERIFY(param("maze", "gamma").is_null());
  }

  void theGraphsNameDescriptionAndParameters() {
    w_->scene()->clearSelection();
    QTRY_VERIFY(w_->inspector()->shownNode().isEmpty());
    auto* name = editor<QLineEdit>("@name");
    QVERIFY(name);
    name->selectAll();
    QTest::keyClicks(name, "My maze");
    QTest::keyClick(name, Qt::Key_Return);
    QCOMPARE(w_->document()->name(), QString("My maze"));
    auto* p = editor<QLineEdit>("directions");
    QVERIFY(p);
    p->selectAll();
    QTest::keyClicks(p, "8");
    QTest::keyClick(p, Qt::Key_Return);
    QVERIFY_JSON(w_->document()->graphParams()["directions"]["value"], Json(8));
    undo();
    undo();
    QVERIFY_JSON(w_->document()->graphParams()["directions"]["value"], Json(4));
    QCOMPARE(w_->document()->name(), QString("Tutorial: a robot learns a maze"));
  }

  // Every parameter has its help and its default in view, not only in a tooltip.
  void helpAndDefaultsAreVisible() {
    select("learner");
    QCoreApplication::processEvents();  // new rows show from the event loop
    const auto notes = w_->inspector()->findChildren<QLabel*>("paramNote");
    QStringList texts;
    for (QLabel* l : notes)
      if (l->isVisible()) texts << l->text();
    QVERIFY(texts.join('\n').contains("Discount factor per action."));
    QVERIFY(texts.join('\n').contains("default 0.9"));
  }
};

QTEST_MAIN(InspectorTest)
#include "inspector_test.moc"
