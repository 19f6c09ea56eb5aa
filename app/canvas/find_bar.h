// A one-line search over the canvas, for the window to put above it (Ctrl+F): nodes by id,
// type or parameter value (GraphScene::find). Enter or F3 selects and centres the next match,
// Shift+Enter or Shift+F3 the previous one, Escape closes the bar and gives the canvas back
// its focus.
#pragma once

#include <QStringList>
#include <QWidget>

class QLabel;
class QLineEdit;
class QToolButton;

namespace skygraph::app {

class GraphView;

class FindBar : public QWidget {
  Q_OBJECT

 public:
  explicit FindBar(GraphView* view, QWidget* parent = nullptr);

  QLineEdit* field() const { return field_; }
  const QStringList& matches() const { return matches_; }
  // The match shown, or -1.
  int current() const { return current_; }
  QString status() const;

 public slots:
  // Shows the bar with the field focused and its text selected, ready to type over.
  void activate();
  void findNext();
  void findPrevious();

 signals:
  void closed();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void refresh();
  void showMatch(int index);
  void finish();

  GraphView* view_;
  QLineEdit* field_;
  QLabel* status_;
  QToolButton* previous_;
  QToolButton* next_;
  QToolButton* close_;
  QStringList matches_;
  int current_ = -1;
};

}  // namespace skygraph::app
