// The node types to add: a search box over a tree grouped by category, with the help of the
// current type below. Docked beside the canvas, or opened as a quick-add popup at the mouse
// (Tab or a double-click on empty canvas), where typing a few letters and Enter adds a node.
#pragma once

#include <QSet>
#include <QString>
#include <QWidget>
#include <optional>
#include <vector>

#include "engine/core/registry.h"

class QLabel;
class QMimeData;
class QLineEdit;
class QTreeWidget;
class QTreeWidgetItem;

namespace skygraph::app {

class Palette : public QWidget {
  Q_OBJECT

 public:
  // A composite defined by the document or a library: added by name like any type.
  struct Composite {
    QString name;
    QString help;
  };

  enum class Mode { Docked, Popup };

  // What a type dragged from the palette carries: its name, UTF-8.
  static constexpr const char* kMimeType = "application/x-skygraph-node-type";
  static QMimeData* mimeDataFor(const QString& type);
  // The type a drag carries, or empty.
  static QString typeFrom(const QMimeData* data);

  explicit Palette(const NodeRegistry& registry, Mode mode = Mode::Docked,
                   QWidget* parent = nullptr);

  // A popup at `screen_pos`, search box focused; it closes, and deletes itself, after a choice
  // or on Escape or a click elsewhere. Connect addRequested to add the node.
  static Palette* popup(const NodeRegistry& registry, const std::vector<Composite>& composites,
                        const QPoint& screen_pos, QWidget* parent);

  void setComposites(const std::vector<Composite>& composites);
  Mode mode() const { return mode_; }

  // Shows the types whose name, category or help contains `text` (case-insensitive).
  void setFilter(const QString& text);
  QString filter() const;
  // Offers only `types` (the ones that can take a link being drawn, say), and says why in the
  // search box; an empty `reason` and no call offer everything.
  void restrictTo(const QStringList& types, const QString& reason);
  // The type names shown, in order.
  QStringList visibleTypes() const;
  QString currentType() const;
  QString helpText() const;

  QLineEdit* searchBox() const { return search_; }
  QTreeWidget* tree() const { return tree_; }

 signals:
  void addRequested(const QString& type);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  void rebuild();
  // Text colors picked against the current palette, so that a dark theme stays readable.
  void applyThemeColors();
  void choose(QTreeWidgetItem* item);
  void showHelp(QTreeWidgetItem* item);
  QTreeWidgetItem* firstVisibleType() const;

  const NodeRegistry& registry_;
  Mode mode_;
  std::vector<Composite> composites_;
  QLineEdit* search_;
  QTreeWidget* tree_;
  QLabel* help_;
  std::optional<QSet<QString>> allowed_;
  bool recoloring_ = false;
};

}  // namespace skygraph::app
