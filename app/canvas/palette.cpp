#include "app/canvas/palette.h"

#include <QCoreApplication>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMimeData>
#include <QScreen>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <map>

#include "app/canvas/canvas_colors.h"

namespace skygraph::app {
namespace {

constexpr int kTypeRole = Qt::UserRole;
constexpr int kHelpRole = Qt::UserRole + 1;
constexpr int kSearchRole = Qt::UserRole + 2;
constexpr int kCategoryRole = Qt::UserRole + 3;

QColor blend(const QColor& a, const QColor& b, double t) {
  return QColor::fromRgbF(float(a.redF() * (1 - t) + b.redF() * t),
                          float(a.greenF() * (1 - t) + b.greenF() * t),
                          float(a.blueF() * (1 - t) + b.blueF() * t));
}

// The tree hands a dragged type to Qt's drag as a mime type that the canvas accepts.
class TypeTree : public QTreeWidget {
 public:
  using QTreeWidget::QTreeWidget;

 protected:
  QStringList mimeTypes() const override { return {QString::fromLatin1(Palette::kMimeType)}; }
  QMimeData* mimeData(const QList<QTreeWidgetItem*>& items) const override {
    for (QTreeWidgetItem* item : items) {
      const QString type = item->data(0, kTypeRole).toString();
      if (!type.isEmpty()) return Palette::mimeDataFor(type);
    }
    return nullptr;
  }
};

QTreeWidgetItem* typeItem(const QString& name, const QString& help, const QString& category) {
  auto* item = new QTreeWidgetItem(QStringList{name});
  item->setData(0, kTypeRole, name);
  item->setData(0, kHelpRole, help);
  item->setData(0, kSearchRole, (name + '\n' + category + '\n' + help).toLower());
  item->setToolTip(0, "<b>" + name.toHtmlEscaped() + "</b><br>" + help.toHtmlEscaped());
  return item;
}

QTreeWidgetItem* categoryItem(const QString& category, int count) {
  auto* item = new QTreeWidgetItem(QStringList{category});
  QFont f = item->font(0);
  f.setBold(true);
  item->setFont(0, f);
  item->setForeground(0, categoryColor(category).darker(160));
  item->setFlags(Qt::ItemIsEnabled);  // a heading, not a choice, nor something to drag
  item->setData(0, kCategoryRole, category);
  item->setData(0, kHelpRole,
                QObject::tr("%n node type(s) in the category %1.", nullptr, count).arg(category));
  return item;
}

}  // namespace

Palette::Palette(const NodeRegistry& registry, Mode mode, QWidget* parent)
    : QWidget(parent), registry_(registry), mode_(mode) {
  search_ = new QLineEdit(this);
  search_->setPlaceholderText(tr("Search node types"));
  search_->setClearButtonEnabled(true);
  search_->installEventFilter(this);
  tree_ = new TypeTree(this);
  tree_->setHeaderHidden(true);
  tree_->setRootIsDecorated(true);
  tree_->setUniformRowHeights(true);
  tree_->installEventFilter(this);
  if (mode == Mode::Docked) {
    tree_->setDragEnabled(true);
    tree_->setDragDropMode(QAbstractItemView::DragOnly);
  }
  help_ = new QLabel(this);
  help_->setWordWrap(true);
  help_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  help_->setTextFormat(Qt::PlainText);
  help_->setMinimumHeight(help_->fontMetrics().lineSpacing() * 4);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(mode == Mode::Popup ? QMargins(6, 6, 6, 6) : QMargins());
  layout->setSpacing(4);
  layout->addWidget(search_);
  layout->addWidget(tree_, 1);
  layout->addWidget(help_);

  connect(search_, &QLineEdit::textChanged, this, &Palette::setFilter);
  // Not itemActivated: some styles activate on a single click, which would add a node each
  // time the user only wanted to read a type's help. Enter is handled in eventFilter().
  connect(tree_, &QTreeWidget::itemDoubleClicked, this,
          [this](QTreeWidgetItem* item) { choose(item); });
  connect(tree_, &QTreeWidget::currentItemChanged, this,
          [this](QTreeWidgetItem* item) { showHelp(item); });

  if (mode == Mode::Popup) {
    setWindowFlags(Qt::Popup);
    setAttribute(Qt::WA_DeleteOnClose);
    resize(320, 420);
  }
  rebuild();
}

QMimeData* Palette::mimeDataFor(const QString& type) {
  auto* data = new QMimeData;
  data->setData(QString::fromLatin1(kMimeType), type.toUtf8());
  data->setText(type);  // for drops on a text field
  return data;
}

QString Palette::typeFrom(const QMimeData* data) {
  if (!data || !data->hasFormat(QString::fromLatin1(kMimeType))) return {};
  return QString::fromUtf8(data->data(QString::fromLatin1(kMimeType)));
}

void Palette::restrictTo(const QStringList& types, const QString& reason) {
  if (reason.isEmpty()) {
    allowed_.reset();
    search_->setPlaceholderText(tr("Search node types"));
  } else {
    allowed_ = QSet<QString>(types.begin(), types.end());
    search_->setPlaceholderText(reason);
  }
  setFilter(search_->text());
}

void Palette::changeEvent(QEvent* event) {
  QWidget::changeEvent(event);
  if (event->type() == QEvent::PaletteChange && !recoloring_) applyThemeColors();
}

void Palette::applyThemeColors() {
  recoloring_ = true;
  const QColor base = tree_->palette().color(QPalette::Base);
  const bool dark = base.lightness() < 128;
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* cat = tree_->topLevelItem(i);
    const QColor c = categoryColor(cat->data(0, kCategoryRole).toString());
    cat->setForeground(0, readableOn(dark ? c.lighter(130) : c.darker(160), base));
  }
  // Qt's placeholder is the text at half alpha, too faint on a dark base: a grey that passes.
  QPalette sp = search_->palette();
  const QColor search_base = sp.color(QPalette::Base);
  sp.setColor(QPalette::PlaceholderText,
              readableOn(blend(sp.color(QPalette::Text), search_base, 0.45), search_base));
  search_->setPalette(sp);
  QPalette hp = help_->palette();
  hp.setColor(QPalette::WindowText,
              readableOn(blend(palette().color(QPalette::WindowText),
                               palette().color(QPalette::Window), 0.3),
                         palette().color(QPalette::Window)));
  help_->setPalette(hp);
  recoloring_ = false;
}

Palette* Palette::popup(const NodeRegistry& registry, const std::vector<Composite>& composites,
                        const QPoint& screen_pos, QWidget* parent) {
  auto* p = new Palette(registry, Mode::Popup, parent);
  p->setComposites(composites);
  QPoint at = screen_pos;
  // Kept on the screen, so that a popup opened near an edge is whole.
  if (QScreen* screen = parent ? parent->screen() : nullptr) {
    const QRect avail = screen->availableGeometry();
    at.setX(std::clamp(at.x(), avail.left(), std::max(avail.left(), avail.right() - p->width())));
    at.setY(std::clamp(at.y(), avail.top(), std::max(avail.top(), avail.bottom() - p->height())));
  }
  p->move(at);
  p->show();
  p->search_->setFocus();
  return p;
}

void Palette::setComposites(const std::vector<Composite>& composites) {
  composites_ = composites;
  rebuild();
}

void Palette::rebuild() {
  tree_->clear();
  // Categories in the registry's order, which puts the engine's own first; types by name.
  std::vector<QString> order;
  std::map<QString, std::vector<const NodeType*>> by_category;
  for (const NodeType& t : registry_.all()) {
    const QString c = QString::fromStdString(t.info.category);
    if (!by_category.count(c)) order.push_back(c);
    by_category[c].push_back(&t);
  }
  for (const QString& c : order) {
    auto& types = by_category[c];
    std::sort(types.begin(), types.end(),
              [](const NodeType* a, const NodeType* b) { return a->info.name < b->info.name; });
    QTreeWidgetItem* cat = categoryItem(c, int(types.size()));
    for (const NodeType* t : types)
      cat->addChild(
          typeItem(QString::fromStdString(t->info.name), QString::fromStdString(t->info.help), c));
    tree_->addTopLevelItem(cat);
  }
  if (!composites_.empty()) {
    const QString c = tr("composites");
    QTreeWidgetItem* cat = categoryItem(c, int(composites_.size()));
    for (const Composite& comp : composites_) cat->addChild(typeItem(comp.name, comp.help, c));
    tree_->addTopLevelItem(cat);
  }
  tree_->expandAll();
  applyThemeColors();
  setFilter(search_->text());
}

void Palette::setFilter(const QString& text) {
  if (search_->text() != text) search_->setText(text);  // comes back here through textChanged
  const QString needle = text.trimmed().toLower();
  const QStringList words = needle.split(' ', Qt::SkipEmptyParts);
  // The best match becomes current, so that Enter takes it: a name that starts with the text,
  // then a name that has it, then any other match in the tree's order.
  QTreeWidgetItem* best = nullptr;
  int best_rank = 3;
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* cat = tree_->topLevelItem(i);
    int shown = 0;
    for (int j = 0; j < cat->childCount(); ++j) {
      QTreeWidgetItem* item = cat->child(j);
      const QString hay = item->data(0, kSearchRole).toString();
      const bool match =
          (!allowed_ || allowed_->contains(item->data(0, kTypeRole).toString())) &&
          std::all_of(words.begin(), words.end(),
                      [&](const QString& w) { return hay.contains(w); });
      item->setHidden(!match);
      shown += match;
      if (!match) continue;
      const QString name = item->data(0, kTypeRole).toString().toLower();
      const int rank = needle.isEmpty()          ? 2
                       : name.startsWith(needle) ? 0
                       : name.contains(needle)   ? 1
                                                 : 2;
      if (rank < best_rank) {
        best = item;
        best_rank = rank;
      }
    }
    cat->setHidden(shown == 0);
    cat->setExpanded(true);
  }
  QTreeWidgetItem* cur = tree_->currentItem();
  const bool cur_shown = cur && !cur->isHidden() && cur->parent() && !cur->parent()->isHidden();
  if (!needle.isEmpty() || !cur_shown) {
    tree_->setCurrentItem(best);
    cur = best;
  }
  if (cur) tree_->scrollToItem(cur);
  showHelp(cur);
}

QString Palette::filter() const {
  return search_->text();
}

QStringList Palette::visibleTypes() const {
  QStringList out;
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* cat = tree_->topLevelItem(i);
    if (cat->isHidden()) continue;
    for (int j = 0; j < cat->childCount(); ++j)
      if (!cat->child(j)->isHidden()) out << cat->child(j)->data(0, kTypeRole).toString();
  }
  return out;
}

QTreeWidgetItem* Palette::firstVisibleType() const {
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) {
    QTreeWidgetItem* cat = tree_->topLevelItem(i);
    if (cat->isHidden()) continue;
    for (int j = 0; j < cat->childCount(); ++j)
      if (!cat->child(j)->isHidden()) return cat->child(j);
  }
  return nullptr;
}

QString Palette::currentType() const {
  QTreeWidgetItem* item = tree_->currentItem();
  return item ? item->data(0, kTypeRole).toString() : QString();
}

QString Palette::helpText() const {
  return help_->text();
}

void Palette::showHelp(QTreeWidgetItem* item) {
  if (!item) {
    help_->setText(tree_->topLevelItemCount() ? tr("No node type matches.") : QString());
    return;
  }
  help_->setText(item->data(0, kHelpRole).toString());
}

void Palette::choose(QTreeWidgetItem* item) {
  if (!item) return;
  const QString type = item->data(0, kTypeRole).toString();
  if (type.isEmpty()) return;
  Q_EMIT addRequested(type);
  if (mode_ == Mode::Popup) close();
}

bool Palette::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress) return QWidget::eventFilter(watched, event);
  auto* key = static_cast<QKeyEvent*>(event);
  if (watched == search_) {
    switch (key->key()) {
      case Qt::Key_Return:
      case Qt::Key_Enter: {
        QTreeWidgetItem* cur = tree_->currentItem();
        choose(cur && !cur->isHidden() ? cur : firstVisibleType());
        return true;
      }
      // The arrows walk the list while the typing stays in the search box.
      case Qt::Key_Down:
      case Qt::Key_Up:
      case Qt::Key_PageDown:
      case Qt::Key_PageUp:
        QCoreApplication::sendEvent(tree_, event);
        return true;
      default:
        break;
    }
  }
  if (key->key() == Qt::Key_Escape && mode_ == Mode::Popup) {
    close();
    return true;
  }
  if (watched == tree_ && (key->key() == Qt::Key_Return || key->key() == Qt::Key_Enter)) {
    choose(tree_->currentItem());
    return true;
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace skygraph::app
