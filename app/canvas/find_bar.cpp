#include "app/canvas/find_bar.h"

#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QToolButton>

#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/node_item.h"

namespace skygraph::app {

FindBar::FindBar(GraphView* view, QWidget* parent) : QWidget(parent), view_(view) {
  field_ = new QLineEdit(this);
  field_->setPlaceholderText(tr("Find a node by id, type or parameter value"));
  field_->setClearButtonEnabled(true);
  field_->installEventFilter(this);
  status_ = new QLabel(this);
  status_->setMinimumWidth(status_->fontMetrics().horizontalAdvance("888 of 888") + 8);
  previous_ = new QToolButton(this);
  previous_->setArrowType(Qt::UpArrow);
  previous_->setToolTip(tr("Previous match (Shift+F3)"));
  next_ = new QToolButton(this);
  next_->setArrowType(Qt::DownArrow);
  next_->setToolTip(tr("Next match (Enter, F3)"));
  close_ = new QToolButton(this);
  close_->setText(QStringLiteral("\u00d7"));
  close_->setToolTip(tr("Close (Esc)"));
  close_->setAutoRaise(true);

  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 3, 6, 3);
  layout->setSpacing(4);
  layout->addWidget(field_, 1);
  layout->addWidget(status_);
  layout->addWidget(previous_);
  layout->addWidget(next_);
  layout->addWidget(close_);

  connect(field_, &QLineEdit::textChanged, this, &FindBar::refresh);
  connect(next_, &QToolButton::clicked, this, &FindBar::findNext);
  connect(previous_, &QToolButton::clicked, this, &FindBar::findPrevious);
  connect(close_, &QToolButton::clicked, this, &FindBar::finish);
  // A rename or a deletion changes what matches.
  GraphDocument* doc = view_->graphScene()->document();
  connect(doc, &GraphDocument::changed, this, [this] {
    if (isVisible()) refresh();
  });
  refresh();
}

QString FindBar::status() const {
  return status_->text();
}

void FindBar::activate() {
  QWidget::show();
  field_->setFocus();
  field_->selectAll();
  refresh();
}

void FindBar::refresh() {
  const QString shown = current_ >= 0 && current_ < matches_.size() ? matches_[current_] : QString();
  matches_ = view_->graphScene()->find(field_->text());
  // Typing on keeps the match in view when it still matches.
  current_ = int(matches_.indexOf(shown));
  if (field_->text().trimmed().isEmpty())
    status_->clear();
  else if (matches_.isEmpty())
    status_->setText(tr("No match"));
  else if (current_ < 0)
    status_->setText(tr("%n match(es)", nullptr, int(matches_.size())));
  else
    status_->setText(tr("%1 of %2").arg(current_ + 1).arg(matches_.size()));
  previous_->setEnabled(!matches_.isEmpty());
  next_->setEnabled(!matches_.isEmpty());
}

void FindBar::showMatch(int index) {
  if (matches_.isEmpty()) return;
  current_ = (index % int(matches_.size()) + int(matches_.size())) % int(matches_.size());
  GraphScene* scene = view_->graphScene();
  const QString id = matches_[current_];
  scene->clearSelection();
  if (NodeItem* item = scene->nodeItem(id)) {
    item->setSelected(true);
    view_->centerOn(item->sceneBoundingRect().center());
  }
  status_->setText(tr("%1 of %2").arg(current_ + 1).arg(matches_.size()));
}

void FindBar::findNext() {
  showMatch(current_ + 1);
}

void FindBar::findPrevious() {
  showMatch(current_ < 0 ? -1 : current_ - 1);
}

void FindBar::finish() {
  hide();
  view_->setFocus();
  Q_EMIT closed();
}

bool FindBar::eventFilter(QObject* watched, QEvent* event) {
  if (watched == field_ && event->type() == QEvent::KeyPress) {
    auto* key = static_cast<QKeyEvent*>(event);
    const bool back = key->modifiers() & Qt::ShiftModifier;
    switch (key->key()) {
      case Qt::Key_Return:
      case Qt::Key_Enter:
      case Qt::Key_F3:
        back ? findPrevious() : findNext();
        return true;
      case Qt::Key_Escape:
        finish();
        return true;
      default:
        break;
    }
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace skygraph::app
