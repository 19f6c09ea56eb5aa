#include "app/maze/maze_view.h"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFontMetricsF>
#include <QLinearGradient>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>
#include <QStringList>
#include <QToolTip>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "app/maze/colormap.h"
#include "app/maze/cov_ellipse.h"

namespace skygraph::app {

namespace {

const QColor kWall(0x22, 0x22, 0x26);
const QColor kStart(0x59, 0xa1, 0x4f);
const QColor kGoal(0xe1, 0x57, 0x59);
const QColor kTrajectory(0xf2, 0x8e, 0x2b);
const QColor kTarget(0xff, 0x4f, 0xb0);
const QColor kModel(0xff, 0x9f, 0x1c);  // the dynamics model's arrows: orange, apart from the greedy ink

QColor alpha(QColor c, double a) {
  c.setAlphaF(static_cast<float>(a));
  return c;
}

QFont pixelFont(const QFont& base, double px, bool bold = false) {
  QFont f = base;
  f.setPixelSize(std::max(1, static_cast<int>(std::lround(px))));
  f.setBold(bold);
  return f;
}

void drawArrow(QPainter& p, QPointF from, QPointF to, double head) {
  const QPointF d = to - from;
  const double len = std::hypot(d.x(), d.y());
  if (len < 1e-9) return;
  const QPointF u = d / len;
  const QPointF n(-u.y(), u.x());
  head = std::min(head, len * 0.6);
  const QPointF base = to - u * head;
  p.drawLine(from, base + u * (head * 0.3));
  const QPolygonF tip({to, base + n * (head * 0.5), base - n * (head * 0.5)});
  p.save();
  p.setBrush(p.pen().color());
  p.setPen(Qt::NoPen);
  p.drawPolygon(tip);
  p.restore();
}

// Text legible over any background: a light halo around dark glyphs.
void drawHaloText(QPainter& p, const QPointF& center, const QString& text, const QFont& font,
                  const QColor& fill, const QColor& halo) {
  QPainterPath path;
  path.addText(0, 0, font, text);
  const QRectF box = path.boundingRect();
  path.translate(center - box.center());
  p.save();
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(halo, font.pixelSize() * 0.22, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  p.drawPath(path);
  p.setPen(Qt::NoPen);
  p.setBrush(fill);
  p.drawPath(path);
  p.restore();
}

QString withMinusSign(QString s) {
  if (s.startsWith(QLatin1Char('-'))) s.replace(0, 1, QChar(0x2212));
  return s;
}

QString tickText(double v) { return withMinusSign(QString::number(v, 'g', 3)); }

// Three significant digits, but returns in the thousands stay plain numbers, not 1.23e+03.
QString valueText(double v) {
  if (std::abs(v) >= 1000.0) return withMinusSign(QString::number(v, 'f', 0));
  return withMinusSign(QString::number(v, 'g', 3));
}

QString coordText(double v) {
  if (std::abs(v) < 0.005) v = 0.0;  // no "-0.00" at the center
  return withMinusSign(QString::number(v, 'f', 2));
}

// Equal up to rounding: a freshly initialised learner's V(x) is one number everywhere, which
// a color scale would stretch into noise.
bool spansValues(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return false;
  return hi - lo > 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi)});
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

MazeView::MazeView(QWidget* parent) : QWidget(parent), placeholder_(tr("This graph has no maze to show.")) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setMouseTracking(true);
}

void MazeView::setSnapshot(const MazeSnapshot& snapshot) {
  snapshot_ = snapshot;
  const auto [lo, hi] = snapshotRange();
  learned_ = snapshot_.valid && spansValues(lo, hi);
  // Only learned snapshots widen the run's range: the flat V(x) of the first episodes is not
  // drawn, and including it would squeeze the colors of everything learned later.
  if (learned_) {
    grown_min_ = grown_ ? std::min(grown_min_, lo) : lo;
    grown_max_ = grown_ ? std::max(grown_max_, hi) : hi;
    grown_ = true;
  }
  rebuildHeatImage();
  if (hover_ && snapshot_.valid) {
    readout_ = readoutAt(hover_->x(), hover_->y());
  } else {
    hover_.reset();
    readout_.clear();
  }
  setToolTip(readout_);
  update();
}

void MazeView::clear() {
  snapshot_ = MazeSnapshot{};
  learned_ = false;
  grown_ = false;
  heat_image_ = QImage();
  hover_.reset();
  readout_.clear();
  setToolTip(QString());
  unsetCursor();
  update();
}

void MazeView::setPlaceholder(const QString& text) {
  placeholder_ = text;
  update();
}

void MazeView::setShowHeatMap(bool on) {
  show_heat_map_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setShowBfs(bool on) {
  show_bfs_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setShowTargets(bool on) {
  show_targets_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setShowArrows(bool on) {
  show_arrows_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setShowWind(bool on) {
  show_wind_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setShowTrajectory(bool on) {
  show_trajectory_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setShowModel(bool on) {
  show_model_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setModelAction(int action) {
  model_action_ = action;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setSmoothHeatMap(bool on) {
  smooth_heat_map_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setLayerShown(Layer layer, bool on) {
  switch (layer) {
    case Layer::Arrows: return setShowArrows(on);
    case Layer::Wind: return setShowWind(on);
    case Layer::Bfs: return setShowBfs(on);
    case Layer::Targets: return setShowTargets(on);
    case Layer::Path: return setShowTrajectory(on);
    case Layer::HeatMap: return setShowHeatMap(on);
    case Layer::Model: return setShowModel(on);
  }
}

bool MazeView::layerShown(Layer layer) const {
  switch (layer) {
    case Layer::Arrows: return show_arrows_;
    case Layer::Wind: return show_wind_;
    case Layer::Bfs: return show_bfs_;
    case Layer::Targets: return show_targets_;
    case Layer::Path: return show_trajectory_;
    case Layer::HeatMap: return show_heat_map_;
    case Layer::Model: return show_model_;
  }
  return false;
}

bool MazeView::layerAvailable(Layer layer) const {
  const MazeSnapshot& m = snapshot_;
  if (!m.valid) return false;
  switch (layer) {
    case Layer::Arrows:
      return learned_ && std::any_of(m.arrows.begin(), m.arrows.end(),
                                     [](const GreedyArrow& a) { return a.dx != 0.0 || a.dy != 0.0; });
    case Layer::Wind:
      return m.wind_n > 0 && m.wind.size() == static_cast<size_t>(m.wind_n) * static_cast<size_t>(m.wind_n) &&
             std::any_of(m.wind.begin(), m.wind.end(), [](const auto& w) { return w[0] != 0.0 || w[1] != 0.0; });
    case Layer::Bfs: return !m.bfs.empty();
    case Layer::Targets: return !m.targets.empty();
    case Layer::Path: return !m.trajectory.empty() || m.robot.has_value();
    case Layer::HeatMap: return !heat_image_.isNull();
    case Layer::Model:
      return model_action_ >= 0 && static_cast<size_t>(model_action_) < m.model_arrows.size() &&
             std::any_of(m.model_arrows[static_cast<size_t>(model_action_)].begin(),
                         m.model_arrows[static_cast<size_t>(model_action_)].end(),
                         [](const GreedyArrow& a) { return a.dx != 0.0 || a.dy != 0.0; });
  }
  return false;
}

void MazeView::setValueRange(double min, double max) {
  if (!std::isfinite(min) || !std::isfinite(max) || max <= min) return;
  value_scale_ = ValueScale::Fixed;
  range_min_ = min;
  range_max_ = max;
  rebuildHeatImage();
  update();
}

void MazeView::clearValueRange() {
  value_scale_ = ValueScale::Growing;
  resetValueRange();
  if (learned_) {
    std::tie(grown_min_, grown_max_) = snapshotRange();
    grown_ = true;
  }
}

void MazeView::resetValueRange() {
  grown_ = false;
  rebuildHeatImage();
  update();
}

void MazeView::setValueScale(ValueScale scale) {
  if (scale == ValueScale::Growing && value_scale_ != ValueScale::Growing) {
    clearValueRange();
    return;
  }
  value_scale_ = scale;
  rebuildHeatImage();
  update();
}

void MazeView::setFontScale(double scale) {
  if (!std::isfinite(scale)) return;
  font_scale_ = std::clamp(scale, 0.5, 4.0);
  update();
}

std::pair<double, double> MazeView::snapshotRange() const {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double v : snapshot_.values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo > hi) return {kNaN, kNaN};
  return {lo, hi};
}

std::pair<double, double> MazeView::valueRange() const {
  switch (value_scale_) {
    case ValueScale::Fixed: return {range_min_, range_max_};
    case ValueScale::Growing:
      // Until this run has a learned snapshot (just after resetValueRange()), the current one.
      if (grown_) return {grown_min_, grown_max_};
      return snapshotRange();
    case ValueScale::PerSnapshot: return snapshotRange();
  }
  return snapshotRange();
}

void MazeView::rebuildHeatImage() {
  const int nx = snapshot_.value_nx;
  const int ny = snapshot_.value_ny;
  heat_image_ = QImage();
  if (!learned_ || nx <= 0 || ny <= 0 ||
      snapshot_.values.size() < static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)) {
    return;
  }
  const auto [lo, hi] = valueRange();
  if (!std::isfinite(lo) || !std::isfinite(hi)) return;
  heat_image_ = QImage(nx, ny, QImage::Format_ARGB32);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const double v = snapshot_.values[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) +
                                        static_cast<std::size_t>(ix)];
      const QColor c = std::isfinite(v) ? viridis(hi > lo ? (v - lo) / (hi - lo) : 0.5) : QColor(Qt::transparent);
      heat_image_.setPixelColor(ix, ny - 1 - iy, c);
    }
  }
}

bool MazeView::heatMapDrawn() const { return show_heat_map_ && !heat_image_.isNull(); }

bool MazeView::arrowsDrawn() const { return show_arrows_ && learned_; }

double MazeView::basePixelSize(const QSizeF& canvas) const {
  const double minSide = std::min(canvas.width(), canvas.height());
  // The widget's font on screen, but never so small that an exported figure is unreadable.
  return std::max(static_cast<double>(QFontInfo(font()).pixelSize()), minSide / 46.0) * font_scale_;
}

MazeView::Layout MazeView::layoutFor(const QSizeF& canvas) const {
  Layout l;
  l.font_px = basePixelSize(canvas);
  if (!snapshot_.valid) return l;
  const double f = l.font_px;
  const QFontMetricsF fm(pixelFont(font(), f));
  const double line = fm.height();
  const double margin = f * 0.8;
  const double captionH = captionText().isEmpty() ? line * 0.5 : line * 1.6;
  const double tickLeft = fm.horizontalAdvance(tickText(-snapshot_.half_size)) + f * 0.7;
  const double tickBottom = line + f * 0.35;
  const double readoutH = line * 1.5;

  // The bar's place is kept whenever there is a V(x) grid, drawn or not: otherwise clicking the
  // heat map's legend entry, or the first learned snapshot, would shift the plane and the legend.
  double barTotal = 0.0;
  double barW = 0.0;
  if (snapshot_.value_nx > 0 && snapshot_.value_ny > 0) {
    double labels = std::max(fm.horizontalAdvance(QStringLiteral("V(x)")),
                             fm.horizontalAdvance(valueText(-0.123)));
    if (heatMapDrawn()) {
      const auto [lo, hi] = valueRange();
      labels = std::max({labels, fm.horizontalAdvance(valueText(lo)), fm.horizontalAdvance(valueText(hi))});
    }
    barW = f * 0.9;
    barTotal = f * 1.0 + barW + f * 0.5 + labels;
  }

  // Every layer keeps its entry, greyed when the snapshot lacks it, so that the legend does not
  // reflow while a run fills the snapshot in.
  static constexpr std::array<Layer, kLayerCount> kOrder = {Layer::Arrows,  Layer::Wind, Layer::Bfs,
                                                            Layer::Targets, Layer::Path, Layer::HeatMap,
                                                            Layer::Model};
  const double entryH = line * 1.45;
  const double gapX = f * 0.5;
  const double gapY = f * 0.3;
  std::vector<double> widths;
  for (Layer layer : kOrder) {
    LegendEntry e;
    e.layer = layer;
    switch (layer) {
      case Layer::Arrows: e.label = tr("Greedy action"); break;
      case Layer::Wind: e.label = tr("Wind"); break;
      case Layer::Bfs: e.label = tr("BFs"); break;
      case Layer::Targets: e.label = tr("DCOB targets"); break;
      case Layer::Path: e.label = tr("Path"); break;
      case Layer::HeatMap: e.label = tr("V(x) heat map"); break;
      case Layer::Model: e.label = tr("Model: %1").arg(modelActionLabel()); break;
    }
    // padding, check box, glyph, label, padding: the same sizes paintLegend() uses
    widths.push_back(f * 0.45 + f * 0.85 + f * 0.4 + f * 2.0 + f * 0.4 + fm.horizontalAdvance(e.label) + f * 0.55);
    l.legend.push_back(e);
  }

  // Below the plane the entries wrap into rows; beside it they stack in a column. Whichever
  // leaves the larger plane wins, so a wide dock gets a column and a tall one a strip.
  const double rowLimit = std::max(10.0, canvas.width() - 2 * margin);
  std::vector<int> rowOf(widths.size(), 0);
  std::vector<double> rowWidth(1, 0.0);
  for (size_t i = 0; i < widths.size(); ++i) {
    double& w = rowWidth.back();
    if (w > 0.0 && w + gapX + widths[i] > rowLimit) rowWidth.push_back(0.0);
    rowWidth.back() += (rowWidth.back() > 0.0 ? gapX : 0.0) + widths[i];
    rowOf[i] = static_cast<int>(rowWidth.size()) - 1;
  }
  const double rows = static_cast<double>(rowWidth.size());
  const double stripH = f * 0.3 + rows * entryH + (rows - 1) * gapY;
  const double columnW = *std::max_element(widths.begin(), widths.end());
  const double columnH = static_cast<double>(widths.size()) * entryH + static_cast<double>(widths.size() - 1) * gapY;

  const double availW = canvas.width() - 2 * margin - tickLeft - barTotal;
  const double availH = canvas.height() - 2 * margin - captionH - tickBottom - readoutH;
  const double sideBelow = std::min(availW, availH - stripH);
  const double sideBeside = std::min(availW - f * 1.2 - columnW, availH);
  bool beside = sideBeside > sideBelow + 0.5 && columnH <= canvas.height() - 2 * margin;
  double side = std::max(10.0, beside ? sideBeside : sideBelow);
  // A small dock with large type (presentation at 1280x720) left a maze a fifth of the dock
  // wide beside the names of its layers: then the column keeps only boxes and glyphs.
  const double compactW = f * (0.45 + 0.85 + 0.4 + 2.0 + 0.55);
  const double sideCompact = std::min(availW - f * 1.2 - compactW, availH);
  if (side < 0.8 * sideCompact && columnH <= canvas.height() - 2 * margin) {
    beside = true;
    side = sideCompact;
    l.legend_labels = false;
  }
  const double legendW = l.legend_labels ? columnW : compactW;

  const double contentW = tickLeft + side + barTotal + (beside ? f * 1.2 + legendW : 0.0);
  const double blockH = captionH + side + tickBottom + readoutH + (beside ? 0.0 : stripH);
  const double x0 = std::max(margin, (canvas.width() - contentW) / 2.0) + tickLeft;
  const double y0 = margin + std::max(0.0, (canvas.height() - 2 * margin - blockH) / 2.0) + captionH;
  l.plane = QRectF(x0, y0, side, side);
  l.caption = QRectF(x0, y0 - captionH, side + barTotal, captionH);
  if (heatMapDrawn()) l.color_bar = QRectF(l.plane.right() + f * 1.0, y0, barW, side);
  l.readout = QRectF(x0 - tickLeft, l.plane.bottom() + tickBottom, tickLeft + side + barTotal, readoutH);

  if (beside) {
    const double x = l.plane.right() + barTotal + f * 1.2;
    double y = std::max(margin, l.plane.center().y() - columnH / 2.0);
    for (size_t i = 0; i < l.legend.size(); ++i) {
      l.legend[i].rect = QRectF(x, y, legendW, entryH);
      y += entryH + gapY;
    }
  } else {
    std::vector<double> cursor(rowWidth.size());
    for (size_t r = 0; r < rowWidth.size(); ++r) cursor[r] = std::max(margin, (canvas.width() - rowWidth[r]) / 2.0);
    for (size_t i = 0; i < l.legend.size(); ++i) {
      const auto r = static_cast<size_t>(rowOf[i]);
      const double y = l.readout.bottom() + f * 0.3 + static_cast<double>(r) * (entryH + gapY);
      l.legend[i].rect = QRectF(cursor[r], y, widths[i], entryH);
      cursor[r] += widths[i] + gapX;
    }
  }
  return l;
}

QRectF MazeView::planeRect(const QSize& canvas) const { return layoutFor(QSizeF(canvas)).plane; }

QRectF MazeView::legendRect(Layer layer, const QSize& canvas) const {
  for (const LegendEntry& e : layoutFor(QSizeF(canvas)).legend) {
    if (e.layer == layer) return e.rect;
  }
  return {};
}

QRectF MazeView::readoutRect(const QSize& canvas) const { return layoutFor(QSizeF(canvas)).readout; }

QPointF MazeView::toCanvas(const QRectF& plane, double x, double y) const {
  const double h = snapshot_.half_size;
  return {plane.left() + (x + h) / (2 * h) * plane.width(), plane.bottom() - (y + h) / (2 * h) * plane.height()};
}

double MazeView::toCanvasLength(const QRectF& plane, double length) const {
  return length / (2 * snapshot_.half_size) * plane.width();
}

void MazeView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  paint(p, QSizeF(size()), true);
}

QImage MazeView::toImage(int size) const {
  size = std::max(size, 16);
  QImage image(size, size, QImage::Format_ARGB32_Premultiplied);
  image.fill(palette().color(QPalette::Window));
  QPainter p(&image);
  paint(p, QSizeF(size, size), false);
  p.end();
  return image;
}

bool MazeView::exportPng(const QString& path, int size) { return toImage(size).save(path, "PNG"); }

void MazeView::paint(QPainter& p, const QSizeF& canvas, bool widget) const {
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setRenderHint(QPainter::TextAntialiasing, true);
  p.fillRect(QRectF(QPointF(0, 0), canvas), palette().color(QPalette::Window));
  const Layout l = layoutFor(canvas);
  if (!snapshot_.valid) {
    paintPlaceholder(p, canvas, l.font_px);
    return;
  }
  if (snapshot_.half_size <= 0.0) return;

  const bool heat = heatMapDrawn();
  // Overlays sit on viridis (dark to bright) or on the palette's base; each needs its own ink.
  const QColor ink = heat ? QColor(Qt::white) : palette().color(QPalette::Text);

  p.fillRect(l.plane, palette().color(QPalette::Base));
  p.save();
  p.setClipRect(l.plane);
  if (heat) paintHeatMap(p, l.plane);
  if (show_wind_) paintWind(p, l.plane, ink);
  if (show_bfs_) paintBfs(p, l.plane, ink);
  if (arrowsDrawn()) paintArrows(p, l.plane);
  paintStartGoal(p, l.plane, l.font_px);
  paintWalls(p, l.plane);
  if (show_targets_) paintTargets(p, l.plane);
  if (show_trajectory_) paintTrajectory(p, l.plane);
  if (show_model_ && layerAvailable(Layer::Model)) paintModel(p, l.plane);
  p.restore();

  paintFrame(p, l);
  if (heat) paintColorBar(p, l);
  paintCaption(p, l);
  paintReadout(p, l, widget);
  paintLegend(p, l);
}

void MazeView::paintPlaceholder(QPainter& p, const QSizeF& canvas, double font_px) const {
  const QFont f = pixelFont(font(), font_px * 1.25);
  const double margin = font_px * 1.5;
  p.save();
  p.setFont(f);
  p.setPen(alpha(palette().color(QPalette::Text), 0.72));
  p.drawText(QRectF(QPointF(0, 0), canvas).adjusted(margin, margin, -margin, -margin),
             Qt::AlignCenter | Qt::TextWordWrap, placeholder_);
  p.restore();
}

void MazeView::paintHeatMap(QPainter& p, const QRectF& plane) const {
  p.save();
  p.setRenderHint(QPainter::SmoothPixmapTransform, smooth_heat_map_);
  if (smooth_heat_map_) {
    // Scaling a few cells straight to hundreds of pixels interpolates against the image edge;
    // a pre-scaled copy keeps the border cells their own color.
    const int factor = std::max(1, 256 / std::max(heat_image_.width(), heat_image_.height()));
    const QImage big = heat_image_.scaled(heat_image_.width() * factor, heat_image_.height() * factor,
                                          Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    p.drawImage(plane, big);
  } else {
    p.drawImage(plane, heat_image_);
  }
  p.restore();
}

void MazeView::paintWind(QPainter& p, const QRectF& plane, const QColor& ink) const {
  const MazeSnapshot& m = snapshot_;
  const int n = m.wind_n;
  if (n <= 0 || m.wind.size() != static_cast<size_t>(n) * static_cast<size_t>(n)) return;
  double wmax = 0.0;
  for (const auto& w : m.wind) wmax = std::max(wmax, std::hypot(w[0], w[1]));
  if (wmax <= 0.0) return;
  p.save();
  const double side = plane.width();
  QPen zone(alpha(ink, 0.28), std::max(1.0, side * 0.0018), Qt::DashLine);
  p.setPen(zone);
  p.setBrush(Qt::NoBrush);
  const QPointF origin = toCanvas(plane, 0.0, 0.0);
  for (double r : {m.rho_w1, m.rho_w2}) {
    if (r > 0.0) p.drawEllipse(origin, toCanvasLength(plane, r), toCanvasLength(plane, r));
  }

  const double h = m.half_size;
  const double spacing = 2.0 * h / n;
  p.setPen(QPen(alpha(ink, 0.42), std::max(1.0, side * 0.0022), Qt::SolidLine, Qt::RoundCap));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = -h + (i + 0.5) * spacing;
      const double y = -h + (j + 0.5) * spacing;
      const auto& w = m.wind[static_cast<size_t>(j * n + i)];
      const double s = std::hypot(w[0], w[1]);
      if (s <= 0.0) continue;
      // w1 is an eighth of w2 in the thesis; with lengths proportional to strength its arrows
      // would vanish, so the length follows the square root and the zone circles carry the rest.
      const double len = spacing * 0.7 * std::sqrt(s / wmax);
      const double ux = w[0] / s;
      const double uy = w[1] / s;
      const QPointF a = toCanvas(plane, x - ux * len / 2, y - uy * len / 2);
      const QPointF b = toCanvas(plane, x + ux * len / 2, y + uy * len / 2);
      drawArrow(p, a, b, toCanvasLength(plane, spacing * 0.16) * font_scale_);
    }
  }
  p.restore();
}

void MazeView::paintBfs(QPainter& p, const QRectF& plane, const QColor& ink) const {
  p.save();
  p.setPen(QPen(alpha(ink, 0.55), std::max(1.0, plane.width() * 0.0018)));
  p.setBrush(Qt::NoBrush);
  for (const BfEllipse& bf : snapshot_.bfs) {
    const EllipseAxes e = covarianceEllipse(bf.covariance);
    p.save();
    p.translate(toCanvas(plane, bf.center[0], bf.center[1]));
    // The canvas y axis points down, which mirrors angles.
    p.rotate(-e.angle * 180.0 / std::numbers::pi);
    p.drawEllipse(QPointF(0, 0), toCanvasLength(plane, e.major), toCanvasLength(plane, e.minor));
    p.restore();
  }
  p.restore();
}

void MazeView::paintWalls(QPainter& p, const QRectF& plane) const {
  const double width = std::max(3.0, plane.width() * 0.009);
  // Dark walls with a light halo read on every viridis cell. Without the heat map the plane is
  // the palette's base, and on a dark base a dark wall would disappear, so it takes the text ink.
  QColor wall = kWall;
  QColor halo = alpha(Qt::white, 0.85);
  if (!heatMapDrawn()) {
    const QColor base = palette().color(QPalette::Base);
    halo = base;
    if (base.lightness() < 128) wall = palette().color(QPalette::Text);
  }
  p.save();
  p.setPen(QPen(halo, width + std::max(2.0, width * 0.6), Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  for (const auto& w : snapshot_.walls) p.drawLine(toCanvas(plane, w[0], w[1]), toCanvas(plane, w[2], w[3]));
  p.setPen(QPen(wall, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
  for (const auto& w : snapshot_.walls) p.drawLine(toCanvas(plane, w[0], w[1]), toCanvas(plane, w[2], w[3]));
  p.restore();
}

void MazeView::paintStartGoal(QPainter& p, const QRectF& plane, double font_px) const {
  const MazeSnapshot& m = snapshot_;
  const QFont label = pixelFont(font(), font_px * 1.05, true);
  p.save();
  const QPointF goal = toCanvas(plane, m.goal[0], m.goal[1]);
  const double gr = toCanvasLength(plane, m.goal_radius);
  p.setPen(QPen(kGoal, std::max(1.5, plane.width() * 0.004)));
  p.setBrush(heatMapDrawn() ? alpha(Qt::white, 0.3) : alpha(kGoal, 0.16));
  p.drawEllipse(goal, gr, gr);
  // Above the circle rather than in it, where the robot ends a successful episode.
  drawHaloText(p, goal + QPointF(0, -gr - font_px * 0.75), tr("G"), label, kGoal.darker(140),
               alpha(Qt::white, 0.9));

  const QPointF start = toCanvas(plane, m.start[0], m.start[1]);
  const double sr = std::max(4.0, plane.width() * 0.012);
  p.setPen(QPen(Qt::white, std::max(1.5, sr * 0.3)));
  p.setBrush(kStart);
  p.drawEllipse(start, sr, sr);
  drawHaloText(p, start + QPointF(0, -sr - font_px * 0.75), tr("S"), label, kStart.darker(150),
               alpha(Qt::white, 0.9));
  p.restore();
}

void MazeView::paintArrows(QPainter& p, const QRectF& plane) const {
  const auto& arrows = snapshot_.arrows;
  double longest = 0.0;
  for (const GreedyArrow& a : arrows) longest = std::max(longest, std::hypot(a.dx, a.dy));
  if (longest <= 0.0) return;
  // Scaled together to about the spacing of a grid of that many arrows, relative lengths kept.
  const double spacing = 2.0 * snapshot_.half_size / std::sqrt(static_cast<double>(arrows.size()));
  const double scale = 0.6 * spacing / longest;
  // Heads and strokes grow with the fonts: on a projector the direction is what must carry.
  const double head = toCanvasLength(plane, spacing * 0.22) * font_scale_;
  const double width = std::max(1.2, plane.width() * 0.0024) * font_scale_;
  const QColor ink = heatMapDrawn() ? QColor(Qt::white) : palette().color(QPalette::Text);
  const QColor shadow = heatMapDrawn() ? alpha(Qt::black, 0.3) : alpha(palette().color(QPalette::Base), 0.8);
  p.save();
  for (int pass = 0; pass < 2; ++pass) {
    p.setPen(pass == 0 ? QPen(shadow, width * 2.4, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin)
                       : QPen(alpha(ink, 0.92), width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    for (const GreedyArrow& a : arrows) {
      const double hx = a.dx * scale / 2;
      const double hy = a.dy * scale / 2;
      drawArrow(p, toCanvas(plane, a.x - hx, a.y - hy), toCanvas(plane, a.x + hx, a.y + hy),
                pass == 0 ? head * 1.15 : head);
    }
  }
  p.restore();
}

QString MazeView::modelActionLabel() const {
  const auto& labels = snapshot_.action_labels;
  if (model_action_ >= 0 && static_cast<size_t>(model_action_) < labels.size() &&
      !labels[static_cast<size_t>(model_action_)].empty())
    return QString::fromStdString(labels[static_cast<size_t>(model_action_)]);
  return tr("action %1").arg(model_action_);
}

// From each BF center to where the model moves it, at true length: a teacher sees the walls in
// the arrows that stop short of them.
void MazeView::paintModel(QPainter& p, const QRectF& plane) const {
  const auto& arrows = snapshot_.model_arrows[static_cast<size_t>(model_action_)];
  const double spacing = 2.0 * snapshot_.half_size / std::sqrt(static_cast<double>(std::max<size_t>(1, arrows.size())));
  const double head = toCanvasLength(plane, spacing * 0.16) * font_scale_;
  const double width = std::max(1.2, plane.width() * 0.0022) * font_scale_;
  p.save();
  for (int pass = 0; pass < 2; ++pass) {
    p.setPen(pass == 0 ? QPen(alpha(Qt::black, 0.45), width * 2.4, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin)
                       : QPen(kModel, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    for (const GreedyArrow& a : arrows) {
      if (a.dx == 0.0 && a.dy == 0.0) continue;
      drawArrow(p, toCanvas(plane, a.x, a.y), toCanvas(plane, a.x + a.dx, a.y + a.dy),
                pass == 0 ? head * 1.15 : head);
    }
  }
  p.restore();
}

void MazeView::paintTargets(QPainter& p, const QRectF& plane) const {
  const double r = std::max(3.5, plane.width() * 0.01);
  const double width = std::max(1.5, plane.width() * 0.0035);
  p.save();
  for (int pass = 0; pass < 2; ++pass) {
    p.setPen(pass == 0 ? QPen(alpha(Qt::black, 0.55), width * 2.2, Qt::SolidLine, Qt::RoundCap)
                       : QPen(kTarget, width, Qt::SolidLine, Qt::RoundCap));
    for (const auto& t : snapshot_.targets) {
      const QPointF c = toCanvas(plane, t[0], t[1]);
      p.drawLine(c + QPointF(-r, -r), c + QPointF(r, r));
      p.drawLine(c + QPointF(-r, r), c + QPointF(r, -r));
    }
  }
  p.restore();
}

void MazeView::paintTrajectory(QPainter& p, const QRectF& plane) const {
  const auto& traj = snapshot_.trajectory;
  const double width = std::max(2.0, plane.width() * 0.005);
  p.save();
  if (traj.size() >= 2) {
    QPolygonF line;
    line.reserve(static_cast<qsizetype>(traj.size()));
    for (const auto& q : traj) line << toCanvas(plane, q[0], q[1]);
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(alpha(Qt::black, 0.45), width * 2.2, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolyline(line);
    p.setPen(QPen(kTrajectory, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolyline(line);
  }
  std::optional<std::array<double, 2>> robot = snapshot_.robot;
  if (!robot && !traj.empty()) robot = traj.back();
  if (robot) {
    const double r = std::max(4.5, plane.width() * 0.014);
    p.setPen(QPen(Qt::white, std::max(1.5, r * 0.3)));
    p.setBrush(kTrajectory);
    p.drawEllipse(toCanvas(plane, (*robot)[0], (*robot)[1]), r, r);
  }
  p.restore();
}

void MazeView::paintFrame(QPainter& p, const Layout& l) const {
  const QColor text = palette().color(QPalette::Text);
  const QFont font_ = pixelFont(font(), l.font_px);
  const QFontMetricsF fm(font_);
  const double h = snapshot_.half_size;
  const double tick = l.font_px * 0.35;
  p.save();
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(alpha(text, 0.7), 1.0));
  p.drawRect(l.plane);
  p.setFont(font_);
  for (double v : {-h, 0.0, h}) {
    const QPointF bx = toCanvas(l.plane, v, -h);
    const QPointF ly = toCanvas(l.plane, -h, v);
    p.setPen(QPen(alpha(text, 0.7), 1.0));
    p.drawLine(bx, bx + QPointF(0, tick));
    p.drawLine(ly, ly - QPointF(tick, 0));
    p.setPen(alpha(text, 0.8));
    const QString s = tickText(v);
    const double w = fm.horizontalAdvance(s);
    p.drawText(QRectF(bx.x() - w / 2 - 2, bx.y() + tick, w + 4, fm.height()), Qt::AlignCenter, s);
    // The ends sit inside the plane's height, so that the y axis's -h clears the x axis's.
    const double top = v == -h ? ly.y() - fm.height() : (v == h ? ly.y() : ly.y() - fm.height() / 2);
    p.drawText(QRectF(ly.x() - tick - w - 4, top, w + 2, fm.height()), Qt::AlignRight | Qt::AlignVCenter, s);
  }
  p.restore();
}

void MazeView::paintColorBar(QPainter& p, const Layout& l) const {
  const QRectF bar = l.color_bar;
  if (bar.isEmpty()) return;
  const auto [lo, hi] = valueRange();
  const QColor text = palette().color(QPalette::Text);
  QLinearGradient g(bar.bottomLeft(), bar.topLeft());
  constexpr int kStops = 16;
  for (int i = 0; i <= kStops; ++i) {
    const double t = static_cast<double>(i) / kStops;
    g.setColorAt(t, viridis(t));
  }
  p.save();
  p.setPen(QPen(alpha(text, 0.6), 1.0));
  p.setBrush(g);
  p.drawRect(bar);

  // With a range wider than this snapshot's (grown or fixed), marks show where today's values
  // sit on it: the students see the map has room to brighten.
  const auto [slo, shi] = snapshotRange();
  if (hi > lo && std::isfinite(slo) && std::isfinite(shi) && (slo > lo || shi < hi)) {
    const double m = l.font_px * 0.4;
    p.setPen(Qt::NoPen);
    p.setBrush(alpha(text, 0.85));
    for (double v : {slo, shi}) {
      const double t = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
      const double y = bar.bottom() - t * bar.height();
      p.drawPolygon(QPolygonF({QPointF(bar.left() - 1.0, y), QPointF(bar.left() - 1.0 - m * 1.2, y - m * 0.7),
                               QPointF(bar.left() - 1.0 - m * 1.2, y + m * 0.7)}));
    }
  }

  const QFont f = pixelFont(font(), l.font_px);
  const QFontMetricsF fm(f);
  p.setFont(f);
  p.setPen(alpha(text, 0.85));
  const double x = bar.right() + l.font_px * 0.5;
  const double w = 1000.0;
  p.drawText(QRectF(x, bar.top(), w, fm.height()), Qt::AlignLeft | Qt::AlignTop, valueText(hi));
  p.drawText(QRectF(x, bar.bottom() - fm.height(), w, fm.height()), Qt::AlignLeft | Qt::AlignBottom, valueText(lo));
  p.setPen(alpha(text, 0.65));
  p.drawText(QRectF(x, bar.center().y() - fm.height() / 2, w, fm.height()), Qt::AlignLeft | Qt::AlignVCenter,
             QStringLiteral("V(x)"));
  p.restore();
}

QString MazeView::captionText() const {
  if (!snapshot_.valid) return QString();
  QStringList parts;
  if (snapshot_.episode >= 0) parts << tr("Episode %1").arg(snapshot_.episode);
  if (std::isfinite(snapshot_.episode_return)) {
    parts << tr("return %1").arg(valueText(std::round(snapshot_.episode_return * 1000.0) / 1000.0));
  }
  if (!learned_) parts << tr("not learned yet");
  return parts.join(QStringLiteral("   "));
}

void MazeView::paintCaption(QPainter& p, const Layout& l) const {
  QString head;
  if (snapshot_.episode >= 0) head = tr("Episode %1").arg(snapshot_.episode);
  QStringList tailParts;
  if (std::isfinite(snapshot_.episode_return)) {
    tailParts << tr("return %1").arg(valueText(std::round(snapshot_.episode_return * 1000.0) / 1000.0));
  }
  if (!learned_) tailParts << tr("not learned yet");
  const QString tail = tailParts.join(QStringLiteral(" \u00b7 "));
  if (head.isEmpty() && tail.isEmpty()) return;
  const QColor text = palette().color(QPalette::Text);
  const QFont bold = pixelFont(font(), l.font_px * 1.15, true);
  const QFont normal = pixelFont(font(), l.font_px * 1.15);
  const QFontMetricsF fb(bold);
  const QFontMetricsF fn(normal);
  const double baseline = l.caption.bottom() - l.font_px * 0.55;
  p.save();
  p.setPen(text);
  double x = l.caption.left();
  if (!head.isEmpty()) {
    p.setFont(bold);
    p.drawText(QPointF(x, baseline), head);
    x += fb.horizontalAdvance(head) + fn.horizontalAdvance(QStringLiteral("   "));
  }
  if (!tail.isEmpty()) {
    p.setFont(normal);
    p.setPen(alpha(text, 0.8));
    p.drawText(QPointF(x, baseline), fn.elidedText(tail, Qt::ElideRight, std::max(0.0, l.caption.right() - x)));
  }
  p.restore();
}

void MazeView::paintReadout(QPainter& p, const Layout& l, bool widget) const {
  // The readout follows the cursor, which an exported figure has none of.
  if (!widget || l.readout.isEmpty()) return;
  const QColor text = palette().color(QPalette::Text);
  QFont f = pixelFont(font(), l.font_px);
  const QString shown = readout_.isEmpty() ? tr("Point at the maze to read V(x) and the greedy action there")
                                           : readout_;
  // A long readout first shrinks a little, then elides: the numbers matter more than the size.
  QFontMetricsF fm(f);
  const double fit = l.readout.width() / std::max(1.0, fm.horizontalAdvance(shown));
  if (fit < 1.0) {
    f = pixelFont(font(), l.font_px * std::max(0.8, fit));
    fm = QFontMetricsF(f);
  }
  p.save();
  p.setFont(f);
  p.setPen(readout_.isEmpty() ? alpha(text, 0.45) : text);
  p.drawText(l.readout, Qt::AlignHCenter | Qt::AlignVCenter,
             fm.elidedText(shown, Qt::ElideRight, l.readout.width()));
  p.restore();

  // The cell the action and Q are read from, so that "nearest grid cell" is visible.
  const MazeSnapshot& m = snapshot_;
  if (hover_ && learned_ && m.value_nx > 0 && m.value_ny > 0) {
    const double h = m.half_size;
    const double cw = 2 * h / m.value_nx;
    const double ch = 2 * h / m.value_ny;
    const int ix = std::clamp(static_cast<int>(std::floor((hover_->x() + h) / cw)), 0, m.value_nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((hover_->y() + h) / ch)), 0, m.value_ny - 1);
    const QRectF cell(toCanvas(l.plane, -h + ix * cw, -h + (iy + 1) * ch),
                      toCanvas(l.plane, -h + (ix + 1) * cw, -h + iy * ch));
    p.save();
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(alpha(Qt::black, 0.5), 3.0));
    p.drawRect(cell);
    p.setPen(QPen(alpha(Qt::white, 0.9), 1.2));
    p.drawRect(cell);
    p.restore();
  }
}

void MazeView::paintLegendGlyph(QPainter& p, Layer layer, const QRectF& box, double font_px) const {
  const bool heat = heatMapDrawn();
  const QColor ink = heat ? QColor(Qt::white) : palette().color(QPalette::Text);
  const QColor text = palette().color(QPalette::Text);
  const double r = font_px * 0.25;
  p.save();
  p.setClipRect(box.adjusted(-1, -1, 1, 1));
  // Each glyph on the ground it has in the plane, so its colors read as they do there.
  if (layer == Layer::HeatMap) {
    QLinearGradient g(box.topLeft(), box.topRight());
    for (int i = 0; i <= 8; ++i) g.setColorAt(i / 8.0, viridis(i / 8.0));
    p.setBrush(g);
  } else {
    p.setBrush(heat ? viridis(0.35) : palette().color(QPalette::Base));
  }
  p.setPen(QPen(alpha(text, 0.3), 1.0));
  p.drawRoundedRect(box, r, r);
  const QPointF c = box.center();
  const double w = box.width();
  const double hgt = box.height();
  switch (layer) {
    case Layer::Arrows: {
      const QPointF a(box.left() + w * 0.18, c.y());
      const QPointF b(box.right() - w * 0.18, c.y());
      const double width = std::max(1.2, font_px * 0.13);
      const QColor shadow = heat ? alpha(Qt::black, 0.3) : alpha(palette().color(QPalette::Base), 0.8);
      p.setPen(QPen(shadow, width * 2.4, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
      drawArrow(p, a, b, font_px * 0.55);
      p.setPen(QPen(alpha(ink, 0.92), width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
      drawArrow(p, a, b, font_px * 0.5);
      break;
    }
    case Layer::Wind: {
      p.setPen(QPen(alpha(ink, 0.42), std::max(1.0, font_px * 0.1), Qt::DashLine));
      p.setBrush(Qt::NoBrush);
      p.drawArc(QRectF(c.x() - w * 0.9, c.y() - hgt * 0.2, w * 1.8, hgt * 1.6), 40 * 16, 100 * 16);
      p.setPen(QPen(alpha(ink, 0.55), std::max(1.0, font_px * 0.12), Qt::SolidLine, Qt::RoundCap));
      drawArrow(p, QPointF(box.left() + w * 0.25, c.y() + hgt * 0.18), QPointF(box.right() - w * 0.25, c.y() + hgt * 0.18),
                font_px * 0.35);
      break;
    }
    case Layer::Bfs: {
      p.setPen(QPen(alpha(ink, 0.7), std::max(1.0, font_px * 0.1)));
      p.setBrush(Qt::NoBrush);
      p.translate(c);
      p.rotate(-20.0);
      p.drawEllipse(QPointF(0, 0), w * 0.34, hgt * 0.28);
      break;
    }
    case Layer::Targets: {
      const double t = hgt * 0.26;
      const double width = std::max(1.5, font_px * 0.16);
      p.setPen(QPen(alpha(Qt::black, 0.55), width * 2.2, Qt::SolidLine, Qt::RoundCap));
      p.drawLine(c + QPointF(-t, -t), c + QPointF(t, t));
      p.drawLine(c + QPointF(-t, t), c + QPointF(t, -t));
      p.setPen(QPen(kTarget, width, Qt::SolidLine, Qt::RoundCap));
      p.drawLine(c + QPointF(-t, -t), c + QPointF(t, t));
      p.drawLine(c + QPointF(-t, t), c + QPointF(t, -t));
      break;
    }
    case Layer::Path: {
      const QPolygonF line({QPointF(box.left() + w * 0.12, c.y() + hgt * 0.2), QPointF(c.x() - w * 0.1, c.y() - hgt * 0.2),
                            QPointF(c.x() + w * 0.12, c.y() + hgt * 0.12), QPointF(box.right() - w * 0.22, c.y() - hgt * 0.1)});
      const double width = std::max(2.0, font_px * 0.2);
      p.setBrush(Qt::NoBrush);
      p.setPen(QPen(alpha(Qt::black, 0.45), width * 2.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
      p.drawPolyline(line);
      p.setPen(QPen(kTrajectory, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
      p.drawPolyline(line);
      const double rr = hgt * 0.2;
      p.setPen(QPen(Qt::white, std::max(1.0, rr * 0.3)));
      p.setBrush(kTrajectory);
      p.drawEllipse(line.back(), rr, rr);
      break;
    }
    case Layer::HeatMap: break;
    case Layer::Model: {
      const double width = std::max(1.2, font_px * 0.13);
      p.setPen(QPen(kModel, width, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
      drawArrow(p, QPointF(box.left() + w * 0.2, c.y() + hgt * 0.15), QPointF(box.right() - w * 0.2, c.y() - hgt * 0.15),
                font_px * 0.45);
      break;
    }
  }
  p.restore();
}

void MazeView::paintLegend(QPainter& p, const Layout& l) const {
  if (l.legend.empty()) return;
  const double f = l.font_px;
  const QFont font_ = pixelFont(font(), f);
  const QColor text = palette().color(QPalette::Text);
  const QColor greyed = palette().color(QPalette::Disabled, QPalette::Text);
  p.save();
  p.setFont(font_);
  for (const LegendEntry& e : l.legend) {
    const bool avail = layerAvailable(e.layer);
    const bool on = layerShown(e.layer);
    const QRectF r = e.rect;
    // A chip, so that the entry reads as something to click.
    p.setPen(QPen(alpha(text, on ? 0.28 : 0.16), 1.0));
    p.setBrush(alpha(text, on ? 0.07 : 0.02));
    p.drawRoundedRect(r.adjusted(0.5, 0.5, -0.5, -0.5), r.height() * 0.3, r.height() * 0.3);

    double x = r.left() + f * 0.45;
    const QRectF box(x, r.center().y() - f * 0.425, f * 0.85, f * 0.85);
    p.setPen(QPen(alpha(text, avail ? 0.75 : 0.4), std::max(1.0, f * 0.08)));
    p.setBrush(on ? alpha(palette().color(QPalette::Highlight), avail ? 1.0 : 0.45) : QColor(Qt::transparent));
    p.drawRoundedRect(box, f * 0.15, f * 0.15);
    if (on) {
      p.setPen(QPen(palette().color(QPalette::HighlightedText), std::max(1.2, f * 0.13), Qt::SolidLine,
                    Qt::RoundCap, Qt::RoundJoin));
      p.drawPolyline(QPolygonF({box.topLeft() + QPointF(box.width() * 0.22, box.height() * 0.52),
                                box.topLeft() + QPointF(box.width() * 0.42, box.height() * 0.72),
                                box.topLeft() + QPointF(box.width() * 0.78, box.height() * 0.3)}));
    }
    x = box.right() + f * 0.4;

    const QRectF glyph(x, r.center().y() - f * 0.6, f * 2.0, f * 1.2);
    p.save();
    p.setOpacity(avail && on ? 1.0 : 0.35);
    paintLegendGlyph(p, e.layer, glyph, f);
    p.restore();
    x = glyph.right() + f * 0.4;
    if (!l.legend_labels) continue;

    p.setPen(avail ? alpha(text, on ? 1.0 : 0.6) : greyed);
    p.setFont(font_);
    p.drawText(QRectF(x, r.top(), r.right() - x, r.height()), Qt::AlignLeft | Qt::AlignVCenter, e.label);
  }
  p.restore();
}

std::optional<MazeView::LegendEntry> MazeView::legendEntryAt(const QPointF& pos) const {
  for (const LegendEntry& e : layoutFor(QSizeF(size())).legend) {
    if (e.rect.contains(pos)) return e;
  }
  return std::nullopt;
}

QString MazeView::readoutAt(double x, double y) const {
  const MazeSnapshot& m = snapshot_;
  QStringList parts;
  parts << tr("x %1   y %2").arg(coordText(x), coordText(y));
  const int nx = m.value_nx;
  const int ny = m.value_ny;
  const size_t cells = nx > 0 && ny > 0 ? static_cast<size_t>(nx) * static_cast<size_t>(ny) : 0;
  if (cells == 0 || m.values.size() < cells) return parts.join(QString());
  if (!learned_) {
    parts << tr("V(x) not learned yet");
    return parts.join(QStringLiteral("   \u00b7   "));
  }
  const double h = m.half_size;
  const auto at = [&](int ix, int iy) {
    return m.values[static_cast<size_t>(iy) * static_cast<size_t>(nx) + static_cast<size_t>(ix)];
  };
  // Cell centers sit half a cell in from the edges; beyond them the border cell's value holds.
  const double u = std::clamp((x + h) / (2 * h) * nx - 0.5, 0.0, nx - 1.0);
  const double w = std::clamp((y + h) / (2 * h) * ny - 0.5, 0.0, ny - 1.0);
  const int ix0 = std::min(static_cast<int>(std::floor(u)), nx - 1);
  const int iy0 = std::min(static_cast<int>(std::floor(w)), ny - 1);
  const int ix1 = std::min(ix0 + 1, nx - 1);
  const int iy1 = std::min(iy0 + 1, ny - 1);
  const double tu = u - ix0;
  const double tw = w - iy0;
  const int nearX = std::clamp(static_cast<int>(std::floor((x + h) / (2 * h) * nx)), 0, nx - 1);
  const int nearY = std::clamp(static_cast<int>(std::floor((y + h) / (2 * h) * ny)), 0, ny - 1);
  const double v00 = at(ix0, iy0), v10 = at(ix1, iy0), v01 = at(ix0, iy1), v11 = at(ix1, iy1);
  double v = (1 - tw) * ((1 - tu) * v00 + tu * v10) + tw * ((1 - tu) * v01 + tu * v11);
  // A blank neighbor would blank its whole quarter of the cell; the nearest cell says more.
  if (!std::isfinite(v)) v = at(nearX, nearY);
  parts << (std::isfinite(v) ? tr("V(x) %1").arg(valueText(v)) : tr("V(x) \u2013"));

  const size_t near = static_cast<size_t>(nearY) * static_cast<size_t>(nx) + static_cast<size_t>(nearX);
  const double q = m.greedy_q.size() >= cells ? m.greedy_q[near] : kNaN;
  if (m.greedy_action.size() >= cells && m.greedy_action[near] >= 0) {
    const int a = m.greedy_action[near];
    QString name = tr("action %1").arg(a);
    if (static_cast<size_t>(a) < m.action_labels.size() && !m.action_labels[static_cast<size_t>(a)].empty()) {
      name = QString::fromStdString(m.action_labels[static_cast<size_t>(a)]);
    }
    parts << (std::isfinite(q) ? tr("greedy %1, Q %2").arg(name, valueText(q)) : tr("greedy %1").arg(name));
  } else if (std::isfinite(q)) {
    parts << tr("greedy Q %1").arg(valueText(q));
  }
  return parts.join(QStringLiteral("   \u00b7   "));
}

void MazeView::updateHover(const QPointF& pos, const QPoint& global) {
  const Layout l = layoutFor(QSizeF(size()));
  std::optional<LegendEntry> entry;
  for (const LegendEntry& e : l.legend) {
    if (e.rect.contains(pos)) entry = e;
  }
  if (entry) {
    setCursor(Qt::PointingHandCursor);
  } else {
    unsetCursor();
  }

  const MazeSnapshot& m = snapshot_;
  std::optional<QPointF> hover;
  if (m.valid && m.half_size > 0.0 && l.plane.contains(pos)) {
    const double h = m.half_size;
    hover = QPointF(-h + (pos.x() - l.plane.left()) / l.plane.width() * 2 * h,
                    -h + (l.plane.bottom() - pos.y()) / l.plane.height() * 2 * h);
  }
  const QString before = readout_;
  hover_ = hover;
  readout_ = hover ? readoutAt(hover->x(), hover->y()) : QString();
  if (entry) {
    setToolTip(layerShown(entry->layer) ? tr("Click to hide: %1").arg(entry->label)
                                        : tr("Click to show: %1").arg(entry->label));
  } else {
    setToolTip(readout_);
  }
  // A shown tooltip stays put by itself; the readout must follow the cursor.
  if (QToolTip::isVisible() && readout_ != before) {
    if (readout_.isEmpty()) {
      QToolTip::hideText();
    } else {
      QToolTip::showText(global, readout_, this);
    }
  }
  if (readout_ != before || hover_) update();
}

void MazeView::mouseMoveEvent(QMouseEvent* event) {
  updateHover(event->position(), event->globalPosition().toPoint());
  QWidget::mouseMoveEvent(event);
}

void MazeView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    if (const std::optional<LegendEntry> e = legendEntryAt(event->position())) {
      setLayerShown(e->layer, !layerShown(e->layer));
      updateHover(event->position(), event->globalPosition().toPoint());
      event->accept();
      return;
    }
  }
  QWidget::mousePressEvent(event);
}

void MazeView::leaveEvent(QEvent* event) {
  if (hover_ || !readout_.isEmpty()) {
    hover_.reset();
    readout_.clear();
    setToolTip(QString());
    update();
  }
  QWidget::leaveEvent(event);
}

void MazeView::contextMenuEvent(QContextMenuEvent* event) {
  QMenu menu(this);
  const auto toggle = [&](const QString& text, bool on, void (MazeView::*set)(bool)) {
    QAction* a = menu.addAction(text);
    a->setCheckable(true);
    a->setChecked(on);
    connect(a, &QAction::toggled, this, set);
  };
  toggle(tr("Value heat map"), show_heat_map_, &MazeView::setShowHeatMap);
  toggle(tr("Smooth heat map"), smooth_heat_map_, &MazeView::setSmoothHeatMap);
  toggle(tr("Greedy actions"), show_arrows_, &MazeView::setShowArrows);
  toggle(tr("Basis functions"), show_bfs_, &MazeView::setShowBfs);
  toggle(tr("DCOB targets"), show_targets_, &MazeView::setShowTargets);
  toggle(tr("Trajectory"), show_trajectory_, &MazeView::setShowTrajectory);
  toggle(tr("Wind"), show_wind_, &MazeView::setShowWind);
  toggle(tr("Dynamics model"), show_model_, &MazeView::setShowModel);
  if (!snapshot_.model_arrows.empty()) {
    QMenu* which = menu.addMenu(tr("Model action"));
    const int saved = model_action_;
    for (int a = 0; a < static_cast<int>(snapshot_.model_arrows.size()); ++a) {
      model_action_ = a;  // for its label
      QAction* item = which->addAction(modelActionLabel());
      item->setCheckable(true);
      item->setChecked(a == saved);
      connect(item, &QAction::triggered, this, [this, a] { setModelAction(a); });
    }
    model_action_ = saved;
  }
  menu.addSeparator();
  QMenu* scale = menu.addMenu(tr("Color scale"));
  const auto scaleItem = [&](const QString& text, ValueScale v) {
    QAction* a = scale->addAction(text);
    a->setCheckable(true);
    a->setChecked(value_scale_ == v);
    a->setEnabled(v != ValueScale::Fixed || value_scale_ == ValueScale::Fixed);
    connect(a, &QAction::triggered, this, [this, v] { setValueScale(v); });
  };
  scaleItem(tr("Grow within the run"), ValueScale::Growing);
  scaleItem(tr("Each snapshot's own range"), ValueScale::PerSnapshot);
  scaleItem(tr("Fixed range"), ValueScale::Fixed);
  scale->addSeparator();
  scale->addAction(tr("Restart the range from this snapshot"), this, [this] { clearValueRange(); });
  menu.addSeparator();
  menu.addAction(tr("Export PNG…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export PNG"), QString(), tr("PNG image (*.png)"));
    if (!path.isEmpty()) exportPng(path, 1024);
  });
  menu.exec(event->globalPos());
}

}  // namespace skygraph::app
