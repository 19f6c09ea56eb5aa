// The window the app tests drive: no recovery offer, no settings of a last session, shown at
// a projector's size and active, so that window shortcuts reach it as they reach a user.
#pragma once

#include <QStandardPaths>
#include <QTest>
#include <memory>

#include "app/window/main_window.h"

namespace skygraph::test {

inline std::unique_ptr<app::MainWindow> shownWindow(const NodeRegistry& registry,
                                                    QSize size = QSize(1280, 720)) {
  QStandardPaths::setTestModeEnabled(true);
  auto w = std::make_unique<app::MainWindow>(
      registry, app::MainWindow::Options{.offer_recovery = false, .restore_settings = false});
  w->resize(size);
  w->show();
  w->activateWindow();
  if (!QTest::qWaitForWindowActive(w.get())) return nullptr;
  return w;
}

}  // namespace skygraph::test
