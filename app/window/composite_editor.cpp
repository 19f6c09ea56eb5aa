#include "app/window/composite_editor.h"

#include <QDialogButtonBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSplitter>
#include <QUndoStack>
#include <QVBoxLayout>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/document/commands.h"
#include "app/inspector/inspector.h"
#include "engine/file/graph_file.h"

namespace skygraph::app {

CompositeEditor::CompositeEditor(GraphDocument* graph, QUndoStack* graph_undo, const QString& name,
                                 QWidget* parent)
    : QDialog(parent), graph_(graph), graph_undo_(graph_undo), name_(name) {
  setWindowTitle(tr("Composite %1 - SkyGraph").arg(name));
  definition_ = graph->compositeDefinition(name);
  // The definition as a document of its own; the graph's composites come along so that nested
  // composite nodes show their ports. They are left out again when writing back.
  Json sub = {{"skygraph", kGraphFormatVersion}, {"name", name.toStdString()}};
  for (const char* key : {"description", "params", "nodes", "links", "ports", "ui"})
    if (definition_.contains(key)) sub[key] = definition_[key];
  const Json whole = graph->toJson();
  if (whole.contains("composites")) sub["composites"] = whole["composites"];
  doc_ = new GraphDocument(graph->registry(), this);
  doc_->fromJson(sub);
  undo_ = new QUndoStack(this);
  scene_ = new GraphScene(doc_, undo_, this);
  view_ = new GraphView(scene_, this);
  inspector_ = new Inspector(doc_, undo_, this);
  problems_ = new QListWidget(this);
  problems_->setMaximumHeight(110);

  auto* split = new QSplitter(this);
  split->addWidget(view_);
  split->addWidget(inspector_);
  split->setStretchFactor(0, 3);
  auto* hint = new QLabel(tr("Editing the composite <b>%1</b>: every instance of it in the graph "
                             "changes. Tab adds a node; Ctrl+Z undoes inside.")
                              .arg(name.toHtmlEscaped()),
                          this);
  auto* buttons = new QDialogButtonBox(this);
  QPushButton* back = buttons->addButton(tr("Back to the graph"), QDialogButtonBox::AcceptRole);
  buttons->addButton(QDialogButtonBox::Cancel);
  connect(back, &QPushButton::clicked, this, [this] {
    apply();
    accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(hint);
  layout->addWidget(split, 1);
  layout->addWidget(problems_);
  layout->addWidget(buttons);

  QAction* undo = undo_->createUndoAction(this);
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this);
  redo->setShortcut(QKeySequence::Redo);
  addAction(undo);
  addAction(redo);
  connect(scene_, &QGraphicsScene::selectionChanged, this, [this] {
    const QStringList ids = scene_->selectedNodeIds();
    inspector_->showNode(ids.size() == 1 ? ids.front() : QString());
  });
  connect(doc_, &GraphDocument::changed, this, &CompositeEditor::refreshProblems);
  resize(1200, 760);
  refreshProblems();
}

void CompositeEditor::showEvent(QShowEvent* e) {
  QDialog::showEvent(e);
  view_->fitAll();  // once the view has its size
}

Json CompositeEditor::graphWithEdits() const {
  Json def = definition_;
  const Json edited = doc_->toJson();
  for (const char* key : {"params", "nodes", "links", "ui"}) {
    if (edited.contains(key))
      def[key] = edited[key];
    else
      def.erase(key);
  }
  Json whole = graph_->toJson();
  whole["composites"][name_.toStdString()] = def;
  return whole;
}

void CompositeEditor::refreshProblems() {
  // Checked as the graph that uses it: an edit that breaks an instance shows here at once.
  problems_->clear();
  const Problems problems =
      loadGraphText(graphWithEdits().dump(), name_.toStdString(), ".", graph_->registry()).problems;
  for (const Problem& p : problems) problems_->addItem(QString::fromStdString(p.format()));
  if (problems.empty()) problems_->addItem(tr("No problems: the graph runs with this composite."));
}

void CompositeEditor::apply() {
  const Json before = graph_->toJson();
  const Json after = graphWithEdits();
  if (after == before) return;
  graph_undo_->push(new ReplaceDocumentCommand(graph_, before, after, tr("Edit composite %1").arg(name_)));
}

}  // namespace skygraph::app
