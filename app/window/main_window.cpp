#include "app/window/main_window.h"

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDesktopServices>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QRegularExpression>
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QStackedWidget>
#include <QStandardPaths>
#include <QStatusBar>
#include <QStyleFactory>
#include <QTextBrowser>
#include <QToolBar>
#include <QUndoStack>
#include <QUrl>
#include <QVBoxLayout>

#include "app/canvas/find_bar.h"
#include "app/canvas/graph_scene.h"
#include "app/canvas/graph_view.h"
#include "app/canvas/node_item.h"
#include "app/canvas/palette.h"
#include "app/document/commands.h"
#include "app/document/composites.h"
#include "app/document/graph_shape.h"
#include "app/help/node_help.h"
#include "app/inspector/inspector.h"
#include "app/maze/maze_view.h"
#include "app/plots/learning_curve.h"
#include "app/plots/probe_plot.h"
#include "app/robot/robot_sampler.h"
#include "app/robot/robot_view.h"
#include "app/run/maze_sampler.h"
#include "app/run/probes.h"
#include "app/run/sweep_follower.h"
#include "app/window/composite_editor.h"
#include "app/window/start_page.h"
#include "engine/run/atomic_file.h"
#include "engine/run/episodes_csv.h"
#include "engine/sweep/sweep_directory.h"

namespace skygraph::app {

MainWindow::MainWindow(const NodeRegistry& registry, Options options, QWidget* parent)
    : QMainWindow(parent), registry_(registry), options_(options) {
  setObjectName("SkyGraphMainWindow");
  base_font_ = QApplication::font();
  doc_ = new GraphDocument(registry_, this);
  undo_ = new QUndoStack(this);
  runner_ = new RunController(registry_, this);
  scene_ = new GraphScene(doc_, undo_, this);
  view_ = new GraphView(scene_, this);
  start_page_ = new StartPage(registry_, shippedGraphsDir(), this);
  // The canvas page: the find bar (Ctrl+F) over the canvas.
  canvas_page_ = new QWidget(this);
  auto* canvas_layout = new QVBoxLayout(canvas_page_);
  canvas_layout->setContentsMargins(0, 0, 0, 0);
  canvas_layout->setSpacing(0);
  find_bar_ = new FindBar(view_, canvas_page_);
  find_bar_->hide();
  canvas_layout->addWidget(find_bar_);
  canvas_layout->addWidget(view_, 1);
  central_ = new QStackedWidget(this);
  central_->addWidget(canvas_page_);
  central_->addWidget(start_page_);
  connect(view_, &GraphView::helpRequested, this, &MainWindow::showNodeHelp);
  connect(view_, &GraphView::openCompositeRequested, this, [this](const QString& id) {
    if (const QString err = openComposite(id); !err.isEmpty())
      status_->setText(tr("Cannot open: %1").arg(err));
  });
  setCentralWidget(central_);
  connect(start_page_, &StartPage::openRequested, this, [this](const QString& f) {
    if (maybeSave()) openFile(f);
  });
  connect(start_page_, &StartPage::newRequested, this, [this] { newGraph(); });
  connect(start_page_, &StartPage::openDialogRequested, this, [this] { openDialog(); });
  buildDocks();
  buildActions();
  status_ = new QLabel(tr("Ready"));
  statusBar()->addWidget(status_, 1);

  connect(doc_, &GraphDocument::changed, this, [this] {
    writeRecovery();
    refreshProblems();
  });
  connect(doc_, &GraphDocument::reset, this, [this] {
    refreshProblems();
    refreshComposites();
    view_->fitAll();
  });
  // Another graph: no view keeps what the last one showed.
  connect(doc_, &GraphDocument::opened, this, &MainWindow::resetViews);
  connect(doc_, &GraphDocument::dirtyChanged, this, [this] { updateTitle(); });
  connect(undo_, &QUndoStack::cleanChanged, this, [this](bool clean) {
    if (clean) doc_->setClean();
  });
  connect(scene_, &QGraphicsScene::selectionChanged, this, [this] {
    const QStringList ids = scene_->selectedNodeIds();
    inspector_->showNode(ids.size() == 1 ? ids.front() : QString());
  });
  connect(scene_, &GraphScene::nodeDoubleClicked, this, [this](const QString& id) {
    const DocNode* n = doc_->node(id);
    if (n && !registry_.find(n->type.toStdString())) openComposite(id);
  });
  connect(scene_, &GraphScene::linkRefused, this,
          [this](const QString& why) { status_->setText(tr("Link refused: %1").arg(why)); });
  connect(runner_, &RunController::episodeFinished, this, &MainWindow::onEpisode);
  connect(runner_, &RunController::stateChanged, this, &MainWindow::onRunState);
  connect(runner_, &RunController::graphEvent, this, &MainWindow::onEngineEvent);
  forwardEdits();
  connect(runner_, &RunController::recording, this, [this](const QString& dir) {
    last_run_dir_ = dir;
    open_run_folder_->setEnabled(true);
    status_->setText(tr("Recording this run in %1").arg(dir));
  });
  connect(runner_, &RunController::recordingFailed, this, [this](const QString& msg) {
    status_->setText(msg);
    addProblem(tr("run: %1").arg(msg));
  });
  connect(runner_, &RunController::failed, this, [this](const QString& msg) {
    status_->setText(tr("Run failed: %1").arg(msg));
    addProblem(tr("run: %1").arg(msg));
  });
  connect(runner_, &RunController::preparationFailed, this, [this](const QString& msg) {
    status_->setText(tr("The graph cannot run yet: see Problems."));
    addProblem(msg);
  });

  QSettings s;
  bool placed = false;
  if (options_.restore_settings) {
    placed = restoreGeometry(s.value("window/geometry").toByteArray());
    restoreState(s.value("window/state").toByteArray());
  }
  fitToScreen(!placed);
  setTheme(options_.restore_settings ? s.value("window/theme", "light").toString() : "light");
  rebuildRecentMenu();
  doc_->clear();
  updateTitle();
  if (options_.offer_recovery) offerRecovery();
}

MainWindow::~MainWindow() {
  runner_->stop();
  // Children go in the order they were made, the document before the undo stack, which still
  // signals while it dies; nobody may hear it then.
  undo_->disconnect();
  doc_->disconnect();
  // The scene announces selection changes while it deletes its items.
  scene_->disconnect(this);
}

void MainWindow::fitToScreen(bool default_size) {
  // A projector's 1280x720 or a laptop's 1366x768 holds the whole window, status bar included.
  const QScreen* sc = screen() ? screen() : QGuiApplication::primaryScreen();
  const QRect avail = sc ? sc->availableGeometry() : QRect(0, 0, 1600, 1000);
  QSize want = default_size ? QSize(1600, 1000) : size();
  want = want.boundedTo(avail.size());
  resize(want);
  if (!avail.contains(frameGeometry())) move(avail.topLeft());
}

QString MainWindow::recoveryPath() {
  const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  QDir().mkpath(dir);
  return dir + "/recovery.json";
}

void MainWindow::buildDocks() {
  auto dock = [this](const QString& title, const QString& name, QWidget* w, Qt::DockWidgetArea a) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(w);
    addDockWidget(a, d);
    return d;
  };
  palette_ = new Palette(registry_, Palette::Mode::Docked, this);
  palette_->setMinimumWidth(180);  // node type names stay whole
  dock(tr("Palette"), "palette", palette_, Qt::LeftDockWidgetArea);
  connect(palette_, &Palette::addRequested, view_, &GraphView::addNodeAtCenter);
  inspector_ = new Inspector(doc_, undo_, this);
  dock(tr("Inspector"), "inspector", inspector_, Qt::RightDockWidgetArea);
  problems_ = new QListWidget(this);
  problems_->setObjectName("problems");
  problems_->setMinimumWidth(240);
  problems_->setWordWrap(true);  // a problem is read whole, not cut at the dock's edge
  problems_->setTextElideMode(Qt::ElideNone);
  problems_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  dock(tr("Problems"), "problems", problems_, Qt::BottomDockWidgetArea);
  connect(problems_, &QListWidget::itemClicked, this, [this](QListWidgetItem* item) {
    // Problems name their node as node 'id'; clicking one selects it on the canvas.
    static const QRegularExpression re("node '([^']+)'");
    const auto m = re.match(item->text());
    if (!m.hasMatch()) return;
    scene_->clearSelection();
    if (QGraphicsItem* n = scene_->nodeItem(m.captured(1).section('/', 0, 0))) {
      n->setSelected(true);
      view_->centerOn(n);
    }
  });
  plot_ = new LearningCurvePlot(this);
  // Never squeezed below a readable plot by the tall docks on the right.
  plot_->setMinimumHeight(200);
  dock(tr("Learning curve"), "curve", plot_, Qt::BottomDockWidgetArea);
  probe_plot_ = new ProbePlot(this);
  probe_plot_->setTimeLabel(tr("simulated time (s)"));
  QDockWidget* probes = dock(tr("Probes"), "probes", probe_plot_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(findChild<QDockWidget*>("curve"), probes);
  findChild<QDockWidget*>("curve")->raise();
  probes_ = std::make_shared<Probes>();
  help_ = new QTextBrowser(this);
  help_->setObjectName("helpText");
  help_->setOpenExternalLinks(false);
  QDockWidget* help_dock = dock(tr("Help"), "help", help_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(findChild<QDockWidget*>("curve"), help_dock);
  help_dock->hide();
  findChild<QDockWidget*>("curve")->raise();  // the learning curve is what a run shows first
  maze_ = new MazeView(this);
  QDockWidget* maze_dock = dock(tr("Maze"), "maze", maze_, Qt::RightDockWidgetArea);
  // The robot view shares the maze's place, as a tab; closed until a run's graph has a robot to
  // draw, when it appears in front (see onRobotPresence()). View > Robot opens it at any time.
  robot_ = new RobotView(this);
  QDockWidget* robot_dock = dock(tr("Robot"), "robot", robot_, Qt::RightDockWidgetArea);
  tabifyDockWidget(maze_dock, robot_dock);
  maze_dock->raise();
  robot_dock->hide();
  // Behind the maze's tab the view is off screen but not hidden: no live frames then.
  connect(robot_dock, &QDockWidget::visibilityChanged, robot_, &RobotView::setSeen);
  // Turned while paused or before a run: the frame of that moment, drawn again.
  connect(robot_, &RobotView::cameraChanged, this, [this] {
    if (runner_->loaded() && runner_->state() != RunController::State::Running)
      runner_->sampleSettled();
  });
  resizeDocks({findChild<QDockWidget*>("inspector"), maze_dock}, {380, 520}, Qt::Vertical);
  resizeDocks({maze_dock}, {560}, Qt::Horizontal);
  resizeDocks({findChild<QDockWidget*>("palette")}, {230}, Qt::Horizontal);
  resizeDocks({findChild<QDockWidget*>("curve")}, {340}, Qt::Vertical);
  resizeDocks({findChild<QDockWidget*>("problems"), findChild<QDockWidget*>("curve")}, {300, 900},
              Qt::Horizontal);
}

void MainWindow::buildActions() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&New"), QKeySequence::New, this, [this] { newGraph(); });
  file->addAction(tr("&Open..."), QKeySequence::Open, this, [this] { openDialog(); });
  recent_menu_ = file->addMenu(tr("Open &Recent"));
  file->addAction(tr("&Save"), QKeySequence::Save, this, [this] {
    if (doc_->path().isEmpty())
      saveAs();
    else
      saveTo(doc_->path());
  });
  QAction* save_as = file->addAction(tr("Save &As..."), this, [this] { saveAs(); });
  // Not every platform's key theme has a Save As key; this one does what users type.
  QList<QKeySequence> save_as_keys = QKeySequence::keyBindings(QKeySequence::SaveAs);
  if (!save_as_keys.contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S)))
    save_as_keys.prepend(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
  save_as->setShortcuts(save_as_keys);
  file->addSeparator();
  file->addAction(tr("Export learning curve..."), this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Export learning curve"), "curve.png",
                                                   tr("PNG (*.png);;SVG (*.svg);;CSV (*.csv)"));
    if (p.endsWith(".svg")) plot_->exportSvg(p);
    else if (p.endsWith(".csv")) plot_->exportCsv(p);
    else if (!p.isEmpty()) plot_->exportPng(p, 1200, 700);
  });
  file->addAction(tr("Export canvas image (PNG, SVG)..."), view_,
                  [this] { view_->exportImageWithDialog(); });
  file->addAction(tr("Export maze view..."), this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Export maze"), "maze.png", tr("PNG (*.png)"));
    if (!p.isEmpty()) maze_->exportPng(p, 900);
  });
  QAction* robot_export = file->addAction(tr("Export robot snapshot..."), this, [this] {
    if (const QString why = robot_->exportRefusal(); !why.isEmpty()) {
      QMessageBox::information(this, tr("Export robot snapshot"), why);
      return;
    }
    const QString p = QFileDialog::getSaveFileName(this, tr("Export robot snapshot"), "robot.png",
                                                   tr("PNG (*.png)"));
    QString err;
    if (!p.isEmpty() && !robot_->exportSnapshot(p, &err))
      QMessageBox::warning(this, tr("Export robot snapshot"), err);
  });
  connect(file, &QMenu::aboutToShow, this,
          [this, robot_export] { robot_export->setEnabled(robot_->exportRefusal().isEmpty()); });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = undo_->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_->createRedoAction(this, tr("&Redo"));
  // The platform's Redo keys, and the two every user types whatever the platform says.
  QList<QKeySequence> redo_keys = QKeySequence::keyBindings(QKeySequence::Redo);
  for (const QKeySequence& k :
       {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)})
    if (!redo_keys.contains(k)) redo_keys << k;
  redo->setShortcuts(redo_keys);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  QAction* cut = edit->addAction(tr("Cu&t"), QKeySequence::Cut, scene_, [this] {
    scene_->copySelection();
    scene_->deleteSelection();
  });
  QAction* copy =
      edit->addAction(tr("&Copy"), QKeySequence::Copy, scene_, [this] { scene_->copySelection(); });
  edit->addAction(tr("&Paste"), QKeySequence::Paste, scene_, [this] { scene_->paste(); });
  QAction* duplicate = edit->addAction(tr("&Duplicate"), QKeySequence(Qt::CTRL | Qt::Key_D), scene_,
                                       [this] { scene_->duplicateSelection(); });
  QAction* del = edit->addAction(tr("De&lete"), QKeySequence::Delete, scene_,
                                 [this] { scene_->deleteSelection(); });
  // What acts on the selection is enabled only while there is one.
  auto sync_selection_actions = [this, cut, copy, duplicate, del] {
    const bool nodes = !scene_->selectedNodeIds().isEmpty();
    const bool any = nodes || !scene_->selectedLinks().empty();
    cut->setEnabled(nodes);
    copy->setEnabled(nodes);
    duplicate->setEnabled(nodes);
    del->setEnabled(any);
  };
  connect(scene_, &QGraphicsScene::selectionChanged, this, sync_selection_actions);
  sync_selection_actions();
  edit->addAction(tr("Select &All"), QKeySequence::SelectAll, scene_, [this] { scene_->selectAll(); });
  edit->addSeparator();
  edit->addAction(tr("&Group into composite..."), QKeySequence(Qt::CTRL | Qt::Key_G), this, [this] {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Group into composite"),
                                               tr("Name of the new composite type:"),
                                               QLineEdit::Normal, "Group", &ok);
    if (!ok) return;
    const QString err = groupSelection(name);
    status_->setText(err.isEmpty() ? tr("Grouped into %1.").arg(name) : tr("Cannot group: %1").arg(err));
  });
  edit->addAction(tr("&Ungroup composite"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_G), this, [this] {
    const QString err = ungroupSelection();
    status_->setText(err.isEmpty() ? tr("Ungrouped.") : tr("Cannot ungroup: %1").arg(err));
  });
  edit->addAction(tr("&Open composite"), QKeySequence(Qt::CTRL | Qt::Key_Return), this, [this] {
    const QStringList ids = scene_->selectedNodeIds();
    const QString err = ids.size() == 1 ? openComposite(ids.front()) : tr("select one composite node");
    if (!err.isEmpty()) status_->setText(tr("Cannot open: %1").arg(err));
  });
  edit->addAction(tr("&Probe the selected node's outputs"), QKeySequence(Qt::CTRL | Qt::Key_P), this,
                  [this] {
                    const QStringList ids = scene_->selectedNodeIds();
                    int n = 0;
                    for (const QString& id : ids) n += probe(id);
                    status_->setText(n ? tr("Probing %1 out-ports; see the Probes tab.").arg(n)
                                       : tr("Select a node with real or integer out-ports to probe."));
                  });
  edit->addAction(tr("Add node..."), this, [this] {
    const QPoint c = view_->viewport()->rect().center();
    view_->openQuickAdd(view_->mapToScene(c), view_->viewport()->mapToGlobal(c));
  });

  edit->addSeparator();
  QAction* find = edit->addAction(tr("&Find node..."), QKeySequence::Find, this, [this] {
    central_->setCurrentWidget(canvas_page_);
    find_bar_->activate();
  });
  find->setObjectName("find");
  QMenu* arrange = menuBar()->addMenu(tr("&Arrange"));
  arrange->addActions(view_->arrangeActions());

  QMenu* viewm = menuBar()->addMenu(tr("&View"));
  viewm->addAction(tr("&Fit graph"), QKeySequence(Qt::Key_F), view_, [this] { view_->fitAll(); });
  viewm->addAction(tr("Zoom &in"), QKeySequence::ZoomIn, view_, [this] { view_->zoomIn(); });
  viewm->addAction(tr("Zoom &out"), QKeySequence::ZoomOut, view_, [this] { view_->zoomOut(); });
  viewm->addSeparator();
  viewm->addAction(findChild<QDockWidget*>("maze")->toggleViewAction());
  viewm->addAction(findChild<QDockWidget*>("robot")->toggleViewAction());
  viewm->addSeparator();
  viewm->addAction(tr("&Light theme"), this, [this] { setTheme("light"); });
  viewm->addAction(tr("&Dark theme"), this, [this] { setTheme("dark"); });

  viewm->addSeparator();
  for (QAction* a : view_->viewActions())
    if (a->objectName() != "presentationMode") viewm->addAction(a);  // the window's own below
  viewm->addSeparator();
  QAction* present =
      viewm->addAction(tr("&Presentation"), this, [this](bool on) { setPresentation(on); });
  present->setObjectName("presentation");
  present->setCheckable(true);
  present->setShortcut(QKeySequence(Qt::Key_F11));
  present->setToolTip(tr("Larger fonts, ports and plot labels, to read on a projector"));

  QMenu* runm = menuBar()->addMenu(tr("&Run"));
  QToolBar* bar = addToolBar(tr("Run"));
  bar->setObjectName("runbar");
  run_ = runm->addAction(tr("&Run"), QKeySequence(Qt::Key_F5), this, [this] {
    if (preview_ || !runner_->loaded() || runner_->state() == RunController::State::Finished ||
        runner_->state() == RunController::State::Failed) {
      if (!startRun(episodes_->value())) return;
    }
    runner_->run();
  });
  pause_ = runm->addAction(tr("&Pause"), QKeySequence(Qt::Key_F6), this, [this] { runner_->pause(); });
  step_episode_ = runm->addAction(tr("Step &episode"), QKeySequence(Qt::Key_F7), this, [this] {
    if ((preview_ || !runner_->loaded()) && !startRun(episodes_->value(), true)) return;
    runner_->stepEpisode();
  });
  step_action_ = runm->addAction(tr("Step &action"), QKeySequence(Qt::Key_F8), this, [this] {
    if ((preview_ || !runner_->loaded()) && !startRun(episodes_->value(), true)) return;
    runner_->stepAction();
  });
  stop_ = runm->addAction(tr("&Stop"), QKeySequence(Qt::SHIFT | Qt::Key_F5), this, [this] { runner_->stop(); });
  reset_ = runm->addAction(tr("Rese&t"), QKeySequence(Qt::CTRL | Qt::Key_R), this,
                           [this] { startRun(episodes_->value(), true); });
  run_->setObjectName("run");
  pause_->setObjectName("pause");
  step_episode_->setObjectName("stepEpisode");
  step_action_->setObjectName("stepAction");
  stop_->setObjectName("stop");
  reset_->setObjectName("reset");
  for (QAction* a : {run_, pause_, step_episode_, step_action_, stop_, reset_}) bar->addAction(a);
  runm->addSeparator();
  // Every run is recorded like `skygraph-run run`: a lesson's run can be resumed or plotted later.
  record_ = runm->addAction(tr("Re&cord runs"), this, [this](bool on) {
    QSettings().setValue("run/record", on);
    applyRecordFolder();
  });
  record_->setObjectName("recordRuns");
  record_->setCheckable(true);
  record_->setChecked(QSettings().value("run/record", true).toBool());
  record_->setToolTip(tr("Each run writes a run directory (graph.json, run.json, episodes.csv, "
                         "events.jsonl, checkpoints/) that skygraph-run resume continues"));
  QAction* folder = runm->addAction(tr("Run &folder..."), this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, tr("Folder for run directories"),
                                                        runFolder());
    if (d.isEmpty()) return;
    QSettings().setValue("run/folder", d);
    applyRecordFolder();
    status_->setText(tr("Runs are recorded under %1").arg(d));
  });
  folder->setObjectName("runFolder");
  open_run_folder_ = runm->addAction(tr("&Open the last run's folder"), this, [this] {
    if (!last_run_dir_.isEmpty()) QDesktopServices::openUrl(QUrl::fromLocalFile(last_run_dir_));
  });
  open_run_folder_->setObjectName("openRunFolder");
  open_run_folder_->setEnabled(false);
  QAction* plot_run = runm->addAction(tr("&Plot a recorded run..."), this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, tr("Run directory to plot"),
                                                        runFolder());
    if (d.isEmpty()) return;
    if (const QString err = plotRunDirectory(d); !err.isEmpty()) {
      status_->setText(err);
      if (options_.offer_recovery) QMessageBox::warning(this, tr("Cannot plot the run"), err);
    }
  });
  plot_run->setObjectName("plotRecordedRun");
  QAction* open_sweep = runm->addAction(tr("Open a s&weep..."), this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, tr("Sweep directory to plot"),
                                                        QDir::currentPath() + "/sweeps");
    if (d.isEmpty()) return;
    if (const QString err = openSweep(d); !err.isEmpty()) {
      status_->setText(err);
      if (options_.offer_recovery) QMessageBox::warning(this, tr("Cannot open the sweep"), err);
    }
  });
  open_sweep->setObjectName("openSweep");
  open_sweep->setToolTip(tr("Plots every run of a sweep directory (skygraph-run sweep), each "
                            "condition as the mean of its seeds with a band; a sweep still "
                            "running is followed until it finishes"));
  plot_run->setToolTip(tr("Adds the learning curve of a run directory (from this app or "
                          "skygraph-run) to the plot"));
  applyRecordFolder();
  bar->addSeparator();
  bar->addWidget(new QLabel(tr(" Episodes ")));
  episodes_ = new QSpinBox;
  episodes_->setObjectName("episodes");
  episodes_->setRange(1, 100000000);
  episodes_->setValue(1000);
  bar->addWidget(episodes_);
  bar->addWidget(new QLabel(tr(" Seed ")));
  seed_ = new QSpinBox;
  seed_->setObjectName("seed");
  seed_->setRange(0, 2147483647);
  seed_->setValue(1);
  bar->addWidget(seed_);
  bar->addWidget(new QLabel(tr(" Speed ")));
  speed_ = new QComboBox;
  speed_->setObjectName("speed");
  // Simulated seconds per second; a demo in class slows the robot down to watch it.
  for (const auto& [label, factor] :
       std::initializer_list<std::pair<QString, double>>{{tr("As fast as possible"), 0.0},
                                                         {tr("0.1x"), 0.1},
                                                         {tr("0.25x"), 0.25},
                                                         {tr("0.5x"), 0.5},
                                                         {tr("1x (real time)"), 1.0},
                                                         {tr("2x"), 2.0},
                                                         {tr("5x"), 5.0},
                                                         {tr("10x"), 10.0}})
    speed_->addItem(label, factor);
  speed_->setToolTip(tr("Simulated time per second of wall-clock time"));
  bar->addWidget(speed_);
  connect(speed_, &QComboBox::currentIndexChanged, this,
          [this](int i) { runner_->setSpeed(speed_->itemData(i).toDouble()); });
  QMenu* helpm = menuBar()->addMenu(tr("&Help"));
  helpm->addAction(tr("&Start page"), this, [this] { showStartPage(); });
  QAction* node_help =
      helpm->addAction(tr("Help on the selected &node"), QKeySequence::HelpContents, this, [this] {
        const QStringList ids = scene_->selectedNodeIds();
        const DocNode* n = ids.size() == 1 ? doc_->node(ids.front()) : nullptr;
        if (n)
          showNodeHelp(n->type);
        else
          status_->setText(tr("Select one node, then press F1 for its help."));
      });
  node_help->setObjectName("nodeHelp");
  helpm->addAction(tr("&Keyboard shortcuts"), this, [this] { showShortcuts(); });
  onRunState(RunController::State::Idle);
}

QString MainWindow::plotRunDirectory(const QString& dir) {
  std::vector<EpisodeRow> rows;
  if (const std::string err = readEpisodesCsv(dir.toStdString(), rows); !err.empty())
    return QString::fromStdString(err);
  const QString name = QFileInfo(dir).fileName();
  QString label = name;
  for (int k = 2; plot_->findRun(label) >= 0; ++k) label = QString("%1 (%2)").arg(name).arg(k);
  const int run = plot_->addRun(label, dir);
  for (const EpisodeRow& r : rows) plot_->appendEpisode(run, r.episode, r.steps, r.wall_time, r.ret);
  status_->setText(tr("Plotted %1 episodes of %2").arg(rows.size()).arg(dir));
  return {};
}

QString MainWindow::openSweep(const QString& dir) {
  Sweep sweep;
  if (const std::string e = readSweepDirectory(dir.toStdString(), sweep); !e.empty())
    return QString::fromStdString(e);
  dropSweep();
  plot_->clear();
  plot_run_ = -1;
  const QString name = QString::fromStdString(sweep.name);
  follower_ = new SweepFollower(dir, std::move(sweep), plot_, this);
  // Conditions as the thesis draws them: the mean over seeds, with a band.
  plot_->setAggregate(LearningCurvePlot::Aggregate::MeanStderr);
  const auto report = [this, name] {
    if (!follower_) return;
    const QString runs = tr("%1 runs of the sweep '%2'").arg(follower_->runsBegun()).arg(name);
    status_->setText(follower_->following()
                         ? tr("Following %1: %2 of %3 episodes")
                               .arg(runs)
                               .arg(follower_->episodesRead())
                               .arg(follower_->episodesPlanned())
                         : tr("Plotted %1").arg(runs));
  };
  connect(follower_, &SweepFollower::progressed, this, report);
  connect(follower_, &SweepFollower::finished, this, report);
  if (!follower_->following() && follower_->runsBegun() == 0) {
    dropSweep();
    return tr("%1: no run of this sweep has episodes yet").arg(dir);
  }
  report();
  return {};
}

void MainWindow::dropSweep() {
  delete follower_;
  follower_ = nullptr;
}

QString MainWindow::runFolder() const {
  return QSettings().value("run/folder", QDir::homePath() + "/skygraph-runs").toString();
}

void MainWindow::applyRecordFolder() {
  runner_->setRecordFolder(record_->isChecked() ? runFolder() : QString());
}

void MainWindow::setTheme(const QString& name) {
  theme_ = name == "dark" ? "dark" : "light";
  QApplication::setStyle(QStyleFactory::create("Fusion"));
  QPalette p;
  if (theme_ == "dark") {
    p.setColor(QPalette::Window, QColor(45, 45, 48));
    p.setColor(QPalette::WindowText, QColor(230, 230, 230));
    p.setColor(QPalette::Base, QColor(30, 30, 32));
    p.setColor(QPalette::AlternateBase, QColor(45, 45, 48));
    p.setColor(QPalette::Text, QColor(230, 230, 230));
    p.setColor(QPalette::Button, QColor(55, 55, 58));
    p.setColor(QPalette::ButtonText, QColor(230, 230, 230));
    p.setColor(QPalette::Highlight, QColor(42, 130, 218));
    p.setColor(QPalette::HighlightedText, Qt::white);
    p.setColor(QPalette::ToolTipBase, QColor(60, 60, 64));
    p.setColor(QPalette::ToolTipText, QColor(230, 230, 230));
    for (auto role : {QPalette::WindowText, QPalette::Text, QPalette::ButtonText})
      p.setColor(QPalette::Disabled, role, QColor(120, 120, 125));
  } else {
    p = QApplication::style()->standardPalette();
  }
  QApplication::setPalette(p);
  if (options_.restore_settings) QSettings().setValue("window/theme", theme_);
}

void MainWindow::setSeed(int seed) { seed_->setValue(seed); }

void MainWindow::updateTitle() {
  const QString name = doc_->path().isEmpty() ? tr("untitled") : QFileInfo(doc_->path()).fileName();
  setWindowTitle(QString("%1[*] - SkyGraph").arg(name));
  setWindowModified(doc_->isDirty());
}

void MainWindow::refreshProblems() {
  problems_->clear();
  QHash<QString, QStringList> by_node;
  static const QRegularExpression re("node '([^'/]+)");
  LoadResult checked = doc_->check();
  Problems all = std::move(checked.problems);
  loadable_ = all.empty();
  // Kept for the preview of the graph as it is now (10,000 nodes load in about 0.3 s).
  checked_ = checked.ok() ? std::make_unique<LoadResult>(std::move(checked)) : nullptr;
  for (Problem& p : doc_->readiness()) all.push_back(std::move(p));
  for (const Problem& p : all) {
    const QString text = QString::fromStdString(p.format());
    addProblem(text);
    const auto m = re.match(QString::fromStdString(p.message));
    if (m.hasMatch()) by_node[m.captured(1)] << QString::fromStdString(p.message);
  }
  scene_->setProblems(by_node);
  if (problems_->count() == 0) problems_->addItem(tr("No problems: the graph is ready to run."));
  else if (doc_->nodes().empty())
    problems_->insertItem(0, tr("The graph is empty: add nodes from the palette (or press Tab on "
                                "the canvas), or open a shipped graph."));
}

void MainWindow::addProblem(const QString& text) {
  auto* item = new QListWidgetItem(text, problems_);
  item->setToolTip(text);
}

void MainWindow::writeRecovery() {
  Json j = {{"path", doc_->path().toStdString()}, {"graph", doc_->toJson()}};
  writeFileAtomically(recoveryPath().toStdString(), j.dump());
}

void MainWindow::offerRecovery() {
  if (!QFile::exists(recoveryPath())) return;
  const auto answer = QMessageBox::question(
      this, tr("Recover unsaved work?"),
      tr("SkyGraph did not close normally last time. Restore the graph you were editing?"));
  if (answer == QMessageBox::Yes)
    restoreRecovery();
  else
    QFile::remove(recoveryPath());
}

bool MainWindow::restoreRecovery() {
  std::string text;
  if (!readWholeFile(recoveryPath().toStdString(), text)) return false;
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("graph") || checkGraphShape(j["graph"]))
    return false;
  undo_->clear();
  resetViews();
  doc_->fromJson(j["graph"]);
  doc_->markDirty();  // restored, but not saved anywhere yet
  updateTitle();
  status_->setText(tr("Restored the graph of the last session."));
  return true;
}

bool MainWindow::openFile(const QString& path) {
  Json value;
  std::string text;
  const QString err = GraphDocument::readFile(path, registry_, value, text);
  if (!err.isEmpty()) {
    // Refused whole: the graph, title and problems on screen stay those of the open graph.
    status_->setText(tr("Could not open %1").arg(path));
    last_error_ = err;
    if (options_.offer_recovery)
      QMessageBox::warning(
          this, tr("Cannot open graph"),
          tr("%1 cannot be opened:\n\n%2").arg(QDir::toNativeSeparators(path), err));
    return false;
  }
  runner_->stop();
  undo_->clear();
  doc_->adopt(path, value, std::move(text));
  addRecent(path);
  updateTitle();
  applyRunSection();
  central_->setCurrentWidget(canvas_page_);
  status_->setText(tr("Opened %1").arg(path));
  preview();
  return true;
}

void MainWindow::applyRunSection() {
  // The graph's own run settings, or the defaults: never what was typed for the last graph.
  Json run = doc_->topLevel("run");
  if (!run.is_object()) run = Json::object();
  const Json episodes = run.value("episodes", Json());
  episodes_->setValue(episodes.is_number_integer()
                          ? static_cast<int>(std::clamp<std::int64_t>(episodes.get<std::int64_t>(),
                                                                      1, episodes_->maximum()))
                          : 1000);
  const Json seed = run.value("seed", Json());
  if (seed.is_number_integer())
    seed_->setValue(
        static_cast<int>(std::clamp<std::int64_t>(seed.get<std::int64_t>(), 0, seed_->maximum())));
}

void MainWindow::resetViews() {
  // An editor of the last graph's composite would write it into this one.
  for (CompositeEditor* e : findChildren<CompositeEditor*>()) e->reject();
  ++view_generation_;
  preview_ = false;
  runner_->stop();
  dropSweep();  // it adds to the plot by the plot's run numbers
  plot_->clear();
  plot_run_ = -1;
  maze_->clear();
  robot_->clear();
  probe_plot_->clear();
}

void MainWindow::preview() {
  // A graph that can run is loaded paused, so that the maze and the robot show what this graph
  // has before the first episode; one that cannot keeps its problems on view.
  if (!loadable_) return;  // as refreshProblems() found it for this graph, just now
  if (startRun(episodes_->value(), /*paused=*/true)) preview_ = true;
}

QString MainWindow::shippedGraphsDir() {
  const QString here = QCoreApplication::applicationDirPath();
  for (const QString& candidate : {here + "/../../graphs", here + "/../share/skygraph/graphs",
                                   QDir::currentPath() + "/graphs", QString(SKYGRAPH_GRAPHS_DIR)})
    if (QFileInfo(candidate).isDir()) return QDir(candidate).canonicalPath();
  return QDir::currentPath();
}

void MainWindow::newGraph() {
  if (!maybeSave()) return;
  runner_->stop();
  undo_->clear();
  doc_->clear();
  applyRunSection();
  central_->setCurrentWidget(canvas_page_);
}

void MainWindow::openDialog() {
  if (!maybeSave()) return;
  const QString start =
      doc_->path().isEmpty() ? shippedGraphsDir() : QFileInfo(doc_->path()).absolutePath();
  const QString p = QFileDialog::getOpenFileName(this, tr("Open graph"), start,
                                                 tr("SkyGraph graphs (*.json);;All files (*)"));
  if (!p.isEmpty()) openFile(p);
}

void MainWindow::showStartPage() {
  start_page_->setRecentFiles(QSettings().value("recent").toStringList());
  central_->setCurrentWidget(start_page_);
}

bool MainWindow::startPageShown() const {
  return central_->currentWidget() == start_page_;
}

void MainWindow::showNodeHelp(const QString& type) {
  const NodeType* t = doc_->nodeType(type);
  help_->setHtml(t ? nodeHelpHtml(*t) : tr("<p>No node type '%1'.</p>").arg(type.toHtmlEscaped()));
  auto* dock = findChild<QDockWidget*>("help");
  dock->show();
  dock->raise();
}

void MainWindow::setPresentation(bool on) {
  if (on == presentation_) return;
  presentation_ = on;
  // Everything a class reads from the back row grows together: the fonts of every view (the
  // plots and the maze take theirs from the application's), and the canvas comes closer.
  const double scale = on ? kPresentationScale : 1.0;
  QFont f = base_font_;
  f.setPointSizeF(base_font_.pointSizeF() * scale);
  QApplication::setFont(f);
  // What a demo does not need makes room on a 1280x720 projector: the editing docks go, and
  // come back as they were.
  for (const char* name : {"palette", "inspector", "problems"}) {
    auto* dock = findChild<QDockWidget*>(name);
    if (on) {
      dock->setProperty("shownBeforePresentation", dock->isVisible());
      dock->hide();
    } else if (dock->property("shownBeforePresentation").toBool()) {
      dock->show();
    }
  }
  view_->setPresentationScale(scale);
  if (QAction* a = findChild<QAction*>("presentation")) a->setChecked(on);
}

void MainWindow::showShortcuts() {
  QString html = tr("<h3>Keyboard shortcuts</h3><table cellpadding=3>");
  QList<QPair<QString, QString>> rows;
  for (QAction* a : findChildren<QAction*>()) {
    if (a->shortcut().isEmpty() || a->text().isEmpty()) continue;
    const QPair<QString, QString> row(a->shortcut().toString(QKeySequence::NativeText),
                                      a->text().remove('&'));
    if (!rows.contains(row)) rows << row;
  }
  rows << QPair<QString, QString>(tr("Tab, double-click"), tr("Quick-add a node on the canvas"))
       << QPair<QString, QString>(tr("Wheel"), tr("Zoom the canvas about the cursor"))
       << QPair<QString, QString>(tr("Middle button, Space+drag"), tr("Pan the canvas"));
  for (const auto& [keys, what] : rows)
    html += "<tr><td><b>" + keys.toHtmlEscaped() + "</b></td><td>" + what.toHtmlEscaped() +
            "</td></tr>";
  html += "</table>";
  help_->setHtml(html);
  auto* dock = findChild<QDockWidget*>("help");
  dock->show();
  dock->raise();
}

void MainWindow::saveAs() {
  const QString start =
      doc_->path().isEmpty() ? shippedGraphsDir() + "/untitled.json" : doc_->path();
  QString p =
      QFileDialog::getSaveFileName(this, tr("Save graph"), start, tr("SkyGraph graphs (*.json)"));
  if (p.isEmpty()) return;
  saveTo(p);
}

bool MainWindow::saveTo(const QString& given) {
  // A graph saved without the suffix would be hidden by the Open dialog's filter.
  const QString path =
      QFileInfo(given).suffix().compare("json", Qt::CaseInsensitive) == 0 ? given : given + ".json";
  const QString err = doc_->save(path);
  if (!err.isEmpty()) {
    QMessageBox::warning(this, tr("Save failed"), err);
    return false;
  }
  undo_->setClean();
  addRecent(path);
  updateTitle();
  status_->setText(tr("Saved %1").arg(path));
  return true;
}

bool MainWindow::maybeSave() {
  if (!doc_->isDirty() || !options_.offer_recovery) return true;
  const auto r = QMessageBox::question(this, tr("Unsaved changes"), tr("Save the changes first?"),
                                       QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (r == QMessageBox::Cancel) return false;
  if (r == QMessageBox::Save) {
    if (doc_->path().isEmpty()) return false;
    return saveTo(doc_->path());
  }
  return true;
}

void MainWindow::addRecent(const QString& path) {
  QSettings s;
  QStringList files = s.value("recent").toStringList();
  const QString abs = QFileInfo(path).absoluteFilePath();
  files.removeAll(abs);
  files.prepend(abs);
  while (files.size() > 10) files.removeLast();
  s.setValue("recent", files);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  if (!recent_menu_) return;
  recent_menu_->clear();
  for (const QString& f : QSettings().value("recent").toStringList())
    recent_menu_->addAction(f, this, [this, f] {
      if (maybeSave()) openFile(f);
    });
  recent_menu_->setEnabled(!recent_menu_->isEmpty());
}

bool MainWindow::startRun(long episodes, bool paused) {
  preview_ = false;
  const QString dir = doc_->path().isEmpty() ? QDir::currentPath() : QFileInfo(doc_->path()).absolutePath();
  const QString source = doc_->path().isEmpty() ? "untitled" : doc_->path();
  const auto seed = static_cast<std::uint64_t>(seed_->value());
  // The graph refreshProblems() just built for the document as it is (it is redone on every
  // change), or a fresh load.
  const QString err = checked_ ? runner_->load(std::move(*checked_), source, seed, episodes)
                               : runner_->load(doc_->toJson(), source, dir, seed, episodes);
  checked_.reset();
  if (!err.isEmpty()) {
    refreshProblems();
    status_->setText(tr("The graph cannot run yet: see Problems."));
    return false;
  }
  // Runs of one graph form one group, so the plot can show their mean and spread. A run reset
  // before it had an episode leaves no curve; each run has a label of its own.
  const bool reuse = plot_run_ >= 0 && plot_->pointCount(plot_run_) == 0;
  auto taken = [&](const QString& l) {
    const int i = plot_->findRun(l);
    return i >= 0 && !(reuse && i == plot_run_);
  };
  QString label = tr("seed %1").arg(seed_->value());
  for (int k = 2; taken(label); ++k) label = tr("seed %1 (%2)").arg(seed_->value()).arg(k);
  if (reuse)
    plot_->renameRun(plot_run_, label);
  else
    plot_run_ = plot_->addRun(label, doc_->path());
  maze_->resetValueRange();
  installSampler();
  if (!paused) runner_->run();
  return true;
}

QString MainWindow::groupSelection(const QString& name) {
  static const QRegularExpression valid("^[A-Za-z][A-Za-z0-9_-]*$");
  if (!valid.match(name).hasMatch())
    return tr("'%1' is not a type name (a letter, then letters, digits, '_' or '-')").arg(name);
  if (registry_.find(name.toStdString())) return tr("'%1' is a built-in node type").arg(name);
  QString err;
  const Json before = doc_->toJson();
  const auto after = groupNodes(before, scene_->selectedNodeIds(), name, doc_->freshId(name.toLower()), &err);
  if (!after) return err;
  undo_->push(new ReplaceDocumentCommand(doc_, before, *after, tr("Group into %1").arg(name)));
  return {};
}

QString MainWindow::ungroupSelection() {
  const QStringList ids = scene_->selectedNodeIds();
  if (ids.size() != 1) return tr("select one composite node");
  const DocNode* n = doc_->node(ids.front());
  const Json def = n ? doc_->compositeDefinition(n->type) : Json();
  if (!def.is_object()) return tr("'%1' is not a composite").arg(ids.front());
  QString err;
  const Json before = doc_->toJson();
  const auto after = ungroupNode(before, ids.front(), def, &err);
  if (!after) return err;
  undo_->push(new ReplaceDocumentCommand(doc_, before, *after, tr("Ungroup %1").arg(ids.front())));
  return {};
}

QString MainWindow::openComposite(const QString& id) {
  const DocNode* n = doc_->node(id);
  if (!n) return tr("no node '%1'").arg(id);
  const Json whole = doc_->toJson();
  const std::string type = n->type.toStdString();
  if (!whole.contains("composites") || !whole["composites"].contains(type))
    return tr("'%1' is not a composite").arg(id);
  if (!whole["composites"][type].is_object())
    return tr("%1 comes from a library file; edit it there").arg(n->type);
  auto* editor = new CompositeEditor(doc_, undo_, n->type, this);
  editor->setAttribute(Qt::WA_DeleteOnClose);
  editor->show();
  return {};
}

void MainWindow::refreshComposites() {
  std::vector<Palette::Composite> list;
  for (const QString& name : doc_->compositeNames())
    if (const NodeType* t = doc_->nodeType(name))
      list.push_back({name, QString::fromStdString(t->info.help)});
  palette_->setComposites(list);
  view_->setComposites(list);
}

int MainWindow::probe(const QString& id, const QString& port) {
  const DocNode* n = doc_->node(id);
  const NodeType* type = n ? doc_->nodeType(n->type) : nullptr;
  if (!type) return 0;
  int added = 0;
  for (const PortSpec& p : type->ports) {
    const bool numeric = p.kind == PortKind::DataOut && (p.type->name == "real" || p.type->name == "int");
    if (!numeric || (!port.isEmpty() && port.toStdString() != p.name)) continue;
    const std::string label = id.toStdString() + "." + p.name;
    if (probe_plot_->findSeries(QString::fromStdString(label)) < 0)
      probe_plot_->addSeries(QString::fromStdString(label));
    if (std::find(probe_labels_.begin(), probe_labels_.end(), label) == probe_labels_.end())
      probe_labels_.push_back(label);
    // The port is read on the engine thread, from the running graph (when there is one).
    runner_->inspect([probes = probes_, label](Graph& g) { probes->add(g, label); });
    ++added;
  }
  return added;
}

void MainWindow::installSampler() {
  auto sampler = std::make_shared<MazeSampler>();
  // Probes chosen before this run start again on the new graph.
  const auto labels = probe_labels_;
  probes_->clear();
  runner_->inspect([probes = probes_, labels](Graph& g) {
    for (const auto& l : labels) probes->add(g, l);
  });
  // The robot: drawn on the engine thread, throttled there, the picture sent over queued.
  auto robot = std::make_shared<RobotSampler>(robot_->request());
  // Pictures of this graph only: those still queued when another graph opens are dropped.
  const int gen = view_generation_;
  connect(
      robot.get(), &RobotSampler::frameReady, robot_,
      [this, gen](const RobotFrame& frame) {
        if (gen == view_generation_) robot_->setFrame(frame);
      },
      Qt::QueuedConnection);
  connect(robot.get(), &RobotSampler::renderFailed, robot_, &RobotView::showRenderError,
          Qt::QueuedConnection);
  runner_->inspect([this, gen](Graph& g) {
    const bool present = RobotSampler::hasSceneSource(g);
    QMetaObject::invokeMethod(
        this,
        [this, gen, present] {
          if (gen == view_generation_) onRobotPresence(present);
        },
        Qt::QueuedConnection);
  });
  runner_->setSampler([this, gen, sampler, robot, probes = probes_](Graph& g, EpisodeLoop& loop,
                                                                    bool settled) {
    if (auto snap = sampler->sample(g, loop, settled))
      QMetaObject::invokeMethod(
          maze_,
          [this, gen, s = *snap] {
            if (gen == view_generation_) maze_->setSnapshot(s);
          },
          Qt::QueuedConnection);
    robot->sample(g, loop, settled);
    if (settled) return;
    auto values = probes->sample(g, loop);
    if (!values.empty())
      QMetaObject::invokeMethod(probe_plot_, [p = probe_plot_, v = std::move(values)] {
        for (const ProbeSample& s : v) {
          int i = p->findSeries(s.label);
          if (i < 0) i = p->addSeries(s.label);
          p->append(i, s.time, s.value);
        }
      }, Qt::QueuedConnection);
  });
  runner_->sampleSettled();
}

void MainWindow::onRobotPresence(bool present) {
  robot_->setRobotPresent(present);
  auto* robot_dock = findChild<QDockWidget*>("robot");
  if (present) {
    robot_dock->show();
    robot_dock->raise();
  } else if (auto* maze_dock = findChild<QDockWidget*>("maze");
             tabifiedDockWidgets(maze_dock).contains(robot_dock)) {
    maze_dock->raise();  // the robot's placeholder need not hide the maze
  }
}

bool MainWindow::runGoing() const {
  if (preview_) return false;  // a preview shows the graph; edits go into the next run
  const auto s = runner_->state();
  return s == RunController::State::Running || s == RunController::State::Paused ||
         s == RunController::State::Preparing;
}

void MainWindow::forwardEdits() {
  // Canvas edits made while a run goes on reach the engine at its next safe point; the engine
  // checks each like a graph file and refuses, with a reason, what it cannot take.
  connect(doc_, &GraphDocument::nodeAdded, this, [this](const QString& id) {
    if (from_engine_ || !runGoing()) return;
    const DocNode* n = doc_->node(id);
    runner_->post(AddModule{id.toStdString(), n->type.toStdString(), n->params});
  });
  connect(doc_, &GraphDocument::nodeRemoved, this, [this](const QString& id) {
    if (!from_engine_ && runGoing()) runner_->post(RemoveModule{id.toStdString()});
  });
  connect(doc_, &GraphDocument::linkAdded, this, [this](const DocLink& l) {
    if (!from_engine_ && runGoing()) runner_->post(Connect{l.from.toStdString(), l.to.toStdString()});
  });
  connect(doc_, &GraphDocument::linkRemoved, this, [this](const DocLink& l) {
    if (!from_engine_ && runGoing())
      runner_->post(Disconnect{l.from.toStdString(), l.to.toStdString()});
  });
  connect(doc_, &GraphDocument::paramChanged, this, [this](const QString& id, const QString& name) {
    if (!from_engine_ && runGoing())
      status_->setText(tr("%1.%2 changed: it takes effect when the run is reset.").arg(id, name));
  });
}

void MainWindow::onEngineEvent(const QString& text) {
  const Json e = Json::parse(text.toStdString(), nullptr, false);
  if (e.is_discarded() || !e.contains("type")) return;
  const std::string type = e["type"];
  if (e.contains("refused")) {
    const QString why = QString::fromStdString(e["refused"].get<std::string>());
    addProblem(tr("run: %1 refused: %2").arg(QString::fromStdString(type), why));
    status_->setText(tr("The engine refused a change: %1").arg(why));
    return;
  }
  if (type == "warning") {
    addProblem(tr("run warning: module '%1': %2")
                   .arg(QString::fromStdString(e.value("module", "")),
                        QString::fromStdString(e.value("message", ""))));
    return;
  }
  if (type == "note") {
    status_->setText(tr("%1: %2").arg(QString::fromStdString(e.value("module", "")),
                                      QString::fromStdString(e.value("message", ""))));
    return;
  }
  // Structure the engine changed itself (a learning strategy growing the graph) appears on the
  // canvas; changes that came from the canvas are there already.
  from_engine_ = true;
  if (type == "add_module") {
    const QString id = QString::fromStdString(e.value("id", ""));
    if (!doc_->node(id)) {
      DocNode n{id, QString::fromStdString(e.value("node_type", "")),
                e.contains("params") ? e["params"] : Json::object(), {}};
      QPointF far(0, 0);
      for (const DocNode& o : doc_->nodes()) far.setY(std::max(far.y(), o.pos.y() + 200));
      n.pos = far;
      doc_->insertNode(n);
      status_->setText(tr("The run added module %1.").arg(id));
    }
  } else if (type == "remove_module") {
    const QString id = QString::fromStdString(e.value("id", ""));
    if (doc_->node(id)) {
      std::vector<DocLink> gone;
      for (const DocLink& l : doc_->links())
        if (l.from.startsWith(id + ".") || l.to.startsWith(id + ".")) gone.push_back(l);
      for (const DocLink& l : gone) doc_->removeLink(l);
      doc_->removeNode(id);
    }
  } else if (type == "connect" || type == "disconnect") {
    const DocLink l{QString::fromStdString(e.value("from", "")), QString::fromStdString(e.value("to", ""))};
    const bool have = std::find(doc_->links().begin(), doc_->links().end(), l) != doc_->links().end();
    if (type == "connect" && !have) doc_->insertLink(l);
    if (type == "disconnect" && have) doc_->removeLink(l);
  }
  from_engine_ = false;
}

void MainWindow::onEpisode(long episode, double ret, long steps, long actions, double, double wall) {
  if (plot_run_ < 0) plot_run_ = plot_->addRun(tr("run"));
  plot_->appendEpisode(plot_run_, static_cast<double>(episode), static_cast<double>(steps),
                       wall, ret);
  status_->setText(tr("Episode %1: return %2, %3 steps, %4 actions")
                       .arg(episode)
                       .arg(ret, 0, 'f', 3)
                       .arg(steps)
                       .arg(actions));
}

void MainWindow::onRunState(RunController::State s) {
  using State = RunController::State;
  const bool preparing = s == State::Preparing;
  // While the graph is prepared on the engine thread, Run waits for it (a run asked for before
  // starts when it is ready).
  run_->setEnabled(s != State::Running && !preparing);
  pause_->setEnabled(s == State::Running);
  stop_->setEnabled(!preview_ && (s == State::Running || s == State::Paused || preparing));
  step_episode_->setEnabled(s != State::Running && s != State::Finished && !preparing);
  step_action_->setEnabled(s != State::Running && s != State::Finished && !preparing);
  const QString name =
      doc_->path().isEmpty() ? tr("the graph") : QFileInfo(doc_->path()).fileName();
  if (preparing) {
    status_->setText(tr("Preparing %1 (its modules start: BF allocations take a few seconds)...")
                         .arg(name));
    preparing_shown_ = true;
  } else if (preparing_shown_) {
    preparing_shown_ = false;
    if (s == State::Paused) status_->setText(tr("%1 is ready to run.").arg(name));
  }
  if (s == State::Finished) status_->setText(tr("Run finished."));
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (runner_->state() == RunController::State::Running && options_.offer_recovery &&
      QMessageBox::question(
          this, tr("A run is going on"),
          tr("Quit and stop the run after %1 episodes?").arg(runner_->episodesDone())) !=
          QMessageBox::Yes) {
    e->ignore();
    return;
  }
  if (!maybeSave()) {
    e->ignore();
    return;
  }
  runner_->stop();
  if (options_.restore_settings) {
    QSettings s;
    s.setValue("window/geometry", saveGeometry());
    s.setValue("window/state", saveState());
  }
  QFile::remove(recoveryPath());
  e->accept();
}

}  // namespace skygraph::app
