// The workbench window: the canvas in the middle; palette, inspector, problems, learning curve,
// maze and robot views in docks; run controls in a toolbar; files, recent files, recovery and themes.
#pragma once

#include <QMainWindow>
#include <QPointer>
#include <memory>

#include "app/document/graph_document.h"
#include "app/run/run_controller.h"

class QUndoStack;
class QListWidget;
class QLabel;
class QSpinBox;
class QComboBox;
class QAction;
class QMenu;
class QStackedWidget;
class QTextBrowser;

namespace skygraph::app {

class GraphScene;
class GraphView;
class Palette;
class Inspector;
class LearningCurvePlot;
class MazeView;
class RobotView;
class ProbePlot;
class Probes;
class StartPage;
class FindBar;
class SweepFollower;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  struct Options {
    bool offer_recovery = true;    // off in scripted runs and tests
    bool restore_settings = true;  // window layout and theme of the last session
  };
  MainWindow(const NodeRegistry& registry, Options options, QWidget* parent = nullptr);
  ~MainWindow() override;

  GraphDocument* document() const { return doc_; }
  QUndoStack* undoStack() const { return undo_; }
  GraphScene* scene() const { return scene_; }
  GraphView* view() const { return view_; }
  LearningCurvePlot* plot() const { return plot_; }
  MazeView* mazeView() const { return maze_; }
  RobotView* robotView() const { return robot_; }
  ProbePlot* probePlot() const { return probe_plot_; }
  // Plots the numeric out-ports of node `id` (all of them when `port` is empty) while runs go.
  int probe(const QString& id, const QString& port = QString());
  RunController* runner() const { return runner_; }
  Inspector* inspector() const { return inspector_; }
  QListWidget* problemsList() const { return problems_; }

  // A graph the engine would refuse opens with its problems listed; a file that cannot be read
  // or parsed is refused whole (with a dialog when interactive) and the open graph stays.
  bool openFile(const QString& path);
  // Why the last openFile() refused its file, for scripts and tests.
  const QString& lastError() const { return last_error_; }
  // Where the shipped graphs are, for File > Open and the start page.
  static QString shippedGraphsDir();
  void showStartPage();
  bool startPageShown() const;
  StartPage* startPage() const { return start_page_; }
  // The help panel on a node type: its equations, ports and parameters.
  void showNodeHelp(const QString& type);
  QTextBrowser* helpText() const { return help_; }
  // Presentation: fonts, ports and plot labels scaled for a projector.
  void setPresentation(bool on);
  bool presentation() const { return presentation_; }
  static constexpr double kPresentationScale = 1.5;
  // Groups the selected nodes into a new composite `name` (one undo step); an error or empty.
  QString groupSelection(const QString& name);
  // Expands the selected composite instance back into its nodes; an error or empty.
  QString ungroupSelection();
  // Opens the composite that node `id` instantiates in an editor of its own; an error or empty.
  QString openComposite(const QString& id);
  bool saveTo(const QString& path);
  // Starts (or restarts) a run of the document as it is now; false, with problems shown, when
  // the engine refuses it.
  bool startRun(long episodes, bool paused = false);
  void setTheme(const QString& name);  // "light" or "dark"
  void setSeed(int seed);

  // Where the crash-recovery copy lives; written on every edit, removed on a clean exit.
  static QString recoveryPath();
  // The folder runs are recorded under (Run > Run folder), and the last run's own directory.
  QString runFolder() const;
  // Adds the learning curve of a run directory's episodes.csv to the plot; an error naming the
  // file and line, or empty.
  QString plotRunDirectory(const QString& dir);
  // Plots every run of a sweep directory, each condition a group the plot averages with a
  // band, and follows a sweep still running until its status.json says it finished.
  QString openSweep(const QString& dir);
  SweepFollower* sweepFollower() const { return follower_; }
  const QString& lastRunDirectory() const { return last_run_dir_; }
  // Loads the recovery copy left by a session that did not close normally; false if none.
  bool restoreRecovery();

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void buildActions();
  void buildDocks();
  void updateTitle();
  void refreshProblems();
  void addProblem(const QString& text);
  void writeRecovery();
  void offerRecovery();
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  bool maybeSave();
  void saveAs();
  void newGraph();
  void openDialog();
  void showShortcuts();
  void fitToScreen(bool default_size);
  void applyRunSection();
  void resetViews();
  void preview();
  void onEpisode(long episode, double ret, long steps, long actions, double sim, double wall);
  void onRunState(RunController::State s);
  void installSampler();
  // The run's graph has (or has not) a module that draws a scene: the Robot dock comes forward.
  void onRobotPresence(bool present);
  void onEngineEvent(const QString& json);
  void forwardEdits();
  void refreshComposites();
  bool runGoing() const;

  const NodeRegistry& registry_;
  Options options_;
  GraphDocument* doc_;
  QUndoStack* undo_;
  GraphScene* scene_ = nullptr;
  GraphView* view_ = nullptr;
  Palette* palette_ = nullptr;
  Inspector* inspector_ = nullptr;
  QListWidget* problems_ = nullptr;
  LearningCurvePlot* plot_ = nullptr;
  MazeView* maze_ = nullptr;
  RobotView* robot_ = nullptr;
  ProbePlot* probe_plot_ = nullptr;
  std::shared_ptr<Probes> probes_;
  std::vector<std::string> probe_labels_;  // what the user probed, for this run and the next
  RunController* runner_ = nullptr;
  QLabel* status_ = nullptr;
  QStackedWidget* central_ = nullptr;
  QWidget* canvas_page_ = nullptr;
  FindBar* find_bar_ = nullptr;
  StartPage* start_page_ = nullptr;
  QTextBrowser* help_ = nullptr;
  bool presentation_ = false;
  QFont base_font_;
  QSpinBox* seed_ = nullptr;
  QSpinBox* episodes_ = nullptr;
  QComboBox* speed_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QAction *run_ = nullptr, *pause_ = nullptr, *step_episode_ = nullptr, *step_action_ = nullptr,
          *stop_ = nullptr, *reset_ = nullptr;
  int plot_run_ = -1;
  QString theme_ = "light";
  bool from_engine_ = false;  // while the document takes in a change the engine made
  QString last_error_;
  bool preparing_shown_ = false;  // the status says the graph is being prepared
  QString last_run_dir_;
  QAction* record_ = nullptr;
  QAction* open_run_folder_ = nullptr;
  SweepFollower* follower_ = nullptr;  // the sweep the plot shows, if any
  void dropSweep();
  void applyRecordFolder();
  // The open graph is loaded paused only to show its maze or robot: Run starts a fresh run.
  bool preview_ = false;
  bool loadable_ = false;  // the engine's loader takes the document as it is now
  std::unique_ptr<LoadResult> checked_;  // that load, until a run takes it
  // Bumped when the graph changes: pictures the engine thread sent for the last one are dropped.
  int view_generation_ = 0;
};

}  // namespace skygraph::app
