#include "app/window/start_page.h"

#include <QDir>
#include <QDirIterator>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QTimer>
#include <QUndoStack>
#include <QVBoxLayout>

#include "app/canvas/graph_scene.h"
#include "app/document/graph_document.h"

namespace skygraph::app {

namespace {

constexpr QSize kThumb(200, 120);

// The shipped graphs' folders as a reader meets them: the tutorial first, then the thesis's
// experiments in the order of its chapters.
struct TaskFolder {
  const char* folder;
  const char* title;
};
constexpr TaskFolder kTasks[] = {
    {"tutorial", "Start here: tutorials"},
    {"maze2d", "Maze2D: DCOB, WF-DCOB and the radial action sets (chapter 4)"},
    {"humanoid/crawl", "HumanoidML: crawling (section 4.5.2)"},
    {"humanoid/turn", "HumanoidML: turning (section 4.5.2)"},
    {"humanoid", "HumanoidML: the robot, and motions for dynamics-based allocation"},
    {"bioloid", "BioloidML: the King Spider crawling to a wall (section 4.5.3)"},
    {"bench", "Benchmarks"},
};

struct GraphInfo {
  QString name;
  QString description;
};

GraphInfo readInfo(const NodeRegistry& registry, const QString& path) {
  Json value;
  std::string text;
  if (!GraphDocument::readFile(path, registry, value, text).isEmpty())
    return {QFileInfo(path).fileName(), {}};
  auto field = [&](const char* key) {
    return value.contains(key) && value[key].is_string()
               ? QString::fromStdString(value[key].get<std::string>())
               : QString();
  };
  const QString name = field("name");
  return {name.isEmpty() ? QFileInfo(path).fileName() : name, field("description")};
}

}  // namespace

StartPage::StartPage(const NodeRegistry& registry, const QString& graphs_dir, QWidget* parent)
    : QWidget(parent), registry_(registry), graphs_dir_(graphs_dir) {
  setObjectName("startPage");
  auto* outer = new QVBoxLayout(this);
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  outer->addWidget(scroll);
  auto* body = new QWidget;
  scroll->setWidget(body);
  auto* v = new QVBoxLayout(body);
  v->setSpacing(10);

  auto* title =
      new QLabel(tr("<h2>SkyGraph</h2><p>Draw a learning system as a graph of modules, run it, "
                    "and watch the robot learn. Open a shipped graph below (the tutorial first), "
                    "or start from an empty canvas.</p>"));
  title->setWordWrap(true);
  v->addWidget(title);
  auto* buttons = new QHBoxLayout;
  auto* blank = new QPushButton(tr("New empty graph"));
  blank->setObjectName("startNew");
  auto* open = new QPushButton(tr("Open a graph file..."));
  open->setObjectName("startOpen");
  connect(blank, &QPushButton::clicked, this, &StartPage::newRequested);
  connect(open, &QPushButton::clicked, this, &StartPage::openDialogRequested);
  buttons->addWidget(blank);
  buttons->addWidget(open);
  buttons->addStretch(1);
  v->addLayout(buttons);

  recent_label_ = new QLabel(tr("<b>Recent files</b>"));
  v->addWidget(recent_label_);
  recent_ = new QListWidget;
  recent_->setObjectName("recentFiles");
  connect(recent_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) {
    Q_EMIT openRequested(item->data(Qt::UserRole).toString());
  });
  connect(recent_, &QListWidget::itemClicked, this, [this](QListWidgetItem* item) {
    Q_EMIT openRequested(item->data(Qt::UserRole).toString());
  });
  v->addWidget(recent_);

  // Each task once, in the order above; a graph in a subfolder listed on its own goes there.
  QStringList taken;
  for (const TaskFolder& t : kTasks) {
    const QDir dir(graphs_dir_ + "/" + t.folder);
    if (!dir.exists()) continue;
    QStringList files;
    for (const QString& f : dir.entryList({"*.json"}, QDir::Files, QDir::Name)) {
      const QString path = dir.filePath(f);
      if (!taken.contains(path)) files << path;
    }
    taken << files;
    if (!files.isEmpty()) addTask(v, tr(t.title), files);
  }
  v->addStretch(1);
  setRecentFiles({});
}

void StartPage::addTask(QVBoxLayout* into, const QString& title, const QStringList& files) {
  into->addWidget(new QLabel("<b>" + title.toHtmlEscaped() + "</b>"));
  auto* list = new QListWidget;
  list->setObjectName("startTask");
  list->setViewMode(QListView::IconMode);
  list->setIconSize(kThumb);
  list->setGridSize(QSize(kThumb.width() + 24, kThumb.height() + 56));
  list->setWordWrap(true);
  list->setResizeMode(QListView::Adjust);
  list->setMovement(QListView::Static);
  list->setUniformItemSizes(true);
  list->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  list->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  QPixmap blank(kThumb);
  blank.fill(palette().color(QPalette::Base));
  for (const QString& f : files) {
    const GraphInfo info = readInfo(registry_, f);
    auto* item = new QListWidgetItem(QIcon(blank), info.name, list);
    item->setData(Qt::UserRole, f);
    item->setToolTip("<p><b>" + info.name.toHtmlEscaped() + "</b> — " +
                     QDir(graphs_dir_).relativeFilePath(f).toHtmlEscaped() + "</p><p>" +
                     info.description.toHtmlEscaped() + "</p>");
    shipped_ << f;
  }
  connect(list, &QListWidget::itemClicked, this, [this](QListWidgetItem* item) {
    Q_EMIT openRequested(item->data(Qt::UserRole).toString());
  });
  into->addWidget(list);
  lists_.push_back(list);
}

void StartPage::fitListHeights() {
  // Tall enough for every card at the page's width: the page scrolls, not each task.
  for (QListWidget* list : lists_) {
    const int width = std::max(1, list->viewport()->width());
    const int per_row = std::max(1, width / list->gridSize().width());
    const int rows = (list->count() + per_row - 1) / per_row;
    list->setFixedHeight(rows * list->gridSize().height() + 2 * list->frameWidth() + 6);
  }
}

void StartPage::resizeEvent(QResizeEvent* e) {
  QWidget::resizeEvent(e);
  fitListHeights();
}

void StartPage::setRecentFiles(const QStringList& files) {
  recent_->clear();
  for (const QString& f : files) {
    auto* item = new QListWidgetItem(
        QFileInfo(f).fileName() + "   —   " + QDir::toNativeSeparators(f), recent_);
    item->setData(Qt::UserRole, f);
    item->setToolTip(f);
  }
  // As tall as its rows, up to five; the shipped graphs below stay in view.
  const int rows = std::min<int>(5, static_cast<int>(files.size()));
  recent_->setFixedHeight(rows * recent_->sizeHintForRow(0) + 2 * recent_->frameWidth() + 4);
  recent_->setVisible(!files.isEmpty());
  recent_label_->setVisible(!files.isEmpty());
}

QStringList StartPage::shippedGraphs() const {
  return shipped_;
}

void StartPage::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  fitListHeights();
  if (thumbnails_done_ < shipped_.size())
    QTimer::singleShot(0, this, &StartPage::drawNextThumbnails);
}

void StartPage::drawNextThumbnails() {
  // A few at a time, so that the page is usable at once while the pictures fill in.
  int budget = 4;
  for (QListWidget* list : lists_)
    for (int i = 0; i < list->count() && budget > 0; ++i) {
      QListWidgetItem* item = list->item(i);
      if (item->data(Qt::UserRole + 1).toBool()) continue;
      item->setIcon(QIcon(
          QPixmap::fromImage(thumbnail(registry_, item->data(Qt::UserRole).toString(), kThumb))));
      item->setData(Qt::UserRole + 1, true);
      ++thumbnails_done_;
      --budget;
    }
  if (thumbnails_done_ < shipped_.size() && isVisible())
    QTimer::singleShot(0, this, &StartPage::drawNextThumbnails);
}

QImage StartPage::thumbnail(const NodeRegistry& registry, const QString& path, const QSize& size) {
  QImage img(size, QImage::Format_ARGB32_Premultiplied);
  img.fill(QColor(250, 250, 252));
  GraphDocument doc(registry);
  if (!doc.load(path).isEmpty()) return img;
  QUndoStack undo;
  GraphScene scene(&doc, &undo);
  QPainter p(&img);
  p.setRenderHint(QPainter::Antialiasing);
  const QRectF src = scene.itemsBoundingRect().adjusted(-20, -20, 20, 20);
  scene.render(&p, QRectF(QPointF(0, 0), size), src, Qt::KeepAspectRatio);
  p.setPen(QColor(200, 200, 205));
  p.drawRect(QRectF(0.5, 0.5, size.width() - 1, size.height() - 1));
  return img;
}

}  // namespace skygraph::app
