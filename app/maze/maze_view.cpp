#include "app/maze/maze_view.h"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QFontMetricsF>
#include <QLinearGradient>
#include <QMenu>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>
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

QString tickText(double v) {
  QString s = QString::number(v, 'g', 3);
  if (s.startsWith(QLatin1Char('-'))) s.replace(0, 1, QChar(0x2212));
  return s;
}

}  // namespace

MazeView::MazeView(QWidget* parent) : QWidget(parent) {
  setAttribute(Qt::WA_OpaquePaintEvent);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void MazeView::setSnapshot(const MazeSnapshot& snapshot) {
  snapshot_ = snapshot;
  rebuildHeatImage();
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

void MazeView::setSmoothHeatMap(bool on) {
  smooth_heat_map_ = on;
  update();
  Q_EMIT togglesChanged();
}

void MazeView::setValueRange(double min, double max) {
  if (!std::isfinite(min) || !std::isfinite(max) || max <= min) return;
  fixed_range_ = true;
  range_min_ = min;
  range_max_ = max;
  rebuildHeatImage();
  update();
}

void MazeView::clearValueRange() {
  fixed_range_ = false;
  rebuildHeatImage();
  update();
}

std::pair<double, double> MazeView::valueRange() const {
  if (fixed_range_) return {range_min_, range_max_};
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double v : snapshot_.values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return {lo, hi};
}

void MazeView::rebuildHeatImage() {
  const int nx = snapshot_.value_nx;
  const int ny = snapshot_.value_ny;
  heat_image_ = QImage();
  if (nx <= 0 || ny <= 0 || snapshot_.values.size() < static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny)) {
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

MazeView::Layout MazeView::layoutFor(const QSizeF& canvas) const {
  Layout l;
  const double minSide = std::min(canvas.width(), canvas.height());
  // The widget's font on screen, but never so small that an exported figure is unreadable.
  l.font_px = std::max(static_cast<double>(QFontInfo(font()).pixelSize()), minSide / 46.0);
  const QFontMetricsF fm(pixelFont(font(), l.font_px));
  const double line = fm.height();
  const double margin = l.font_px * 0.8;
  const bool caption = snapshot_.episode >= 0 || std::isfinite(snapshot_.episode_return);
  const double captionH = caption ? line * 1.6 : line * 0.5;
  const double tickLeft = fm.horizontalAdvance(tickText(-snapshot_.half_size)) + l.font_px * 0.7;
  const double tickBottom = line + l.font_px * 0.35;

  double barTotal = 0.0;
  double barW = 0.0;
  if (heatMapDrawn()) {
    const auto [lo, hi] = valueRange();
    barW = l.font_px * 0.9;
    const double labels = std::max({fm.horizontalAdvance(tickText(lo)), fm.horizontalAdvance(tickText(hi)),
                                    fm.horizontalAdvance(QStringLiteral("V(x)"))});
    barTotal = l.font_px * 1.0 + barW + l.font_px * 0.5 + labels;
  }

  const double availW = canvas.width() - 2 * margin - tickLeft - barTotal;
  const double availH = canvas.height() - 2 * margin - captionH - tickBottom;
  const double side = std::max(10.0, std::min(availW, availH));
  const double totalW = tickLeft + side + barTotal;
  const double x0 = (canvas.width() - totalW) / 2.0 + tickLeft;
  const double y0 = margin + captionH + std::max(0.0, (availH - side) / 2.0);
  l.plane = QRectF(x0, y0, side, side);
  l.caption = QRectF(x0, y0 - captionH, side + barTotal, captionH);
  if (barTotal > 0.0) l.color_bar = QRectF(l.plane.right() + l.font_px * 1.0, y0, barW, side);
  return l;
}

QRectF MazeView::planeRect(const QSize& canvas) const { return layoutFor(QSizeF(canvas)).plane; }

QPointF MazeView::toCanvas(const QRectF& plane, double x, double y) const {
  const double h = snapshot_.half_size;
  return {plane.left() + (x + h) / (2 * h) * plane.width(), plane.bottom() - (y + h) / (2 * h) * plane.height()};
}

double MazeView::toCanvasLength(const QRectF& plane, double length) const {
  return length / (2 * snapshot_.half_size) * plane.width();
}

void MazeView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  paint(p, QSizeF(size()));
}

QImage MazeView::toImage(int size) const {
  size = std::max(size, 16);
  QImage image(size, size, QImage::Format_ARGB32_Premultiplied);
  image.fill(palette().color(QPalette::Window));
  QPainter p(&image);
  paint(p, QSizeF(size, size));
  p.end();
  return image;
}

bool MazeView::exportPng(const QString& path, int size) { return toImage(size).save(path, "PNG"); }

void MazeView::paint(QPainter& p, const QSizeF& canvas) const {
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setRenderHint(QPainter::TextAntialiasing, true);
  p.fillRect(QRectF(QPointF(0, 0), canvas), palette().color(QPalette::Window));
  const Layout l = layoutFor(canvas);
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
  if (show_arrows_) paintArrows(p, l.plane);
  paintStartGoal(p, l.plane, l.font_px);
  paintWalls(p, l.plane);
  if (show_targets_) paintTargets(p, l.plane);
  if (show_trajectory_) paintTrajectory(p, l.plane);
  p.restore();

  paintFrame(p, l);
  if (heat) paintColorBar(p, l);
  paintCaption(p, l);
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
      drawArrow(p, a, b, toCanvasLength(plane, spacing * 0.16));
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
  const double head = toCanvasLength(plane, spacing * 0.22);
  const double width = std::max(1.2, plane.width() * 0.0024);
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
    p.drawText(QRectF(ly.x() - tick - w - 4, ly.y() - fm.height() / 2, w + 2, fm.height()),
               Qt::AlignRight | Qt::AlignVCenter, s);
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
  const QFont f = pixelFont(font(), l.font_px);
  const QFontMetricsF fm(f);
  p.setFont(f);
  p.setPen(alpha(text, 0.85));
  const double x = bar.right() + l.font_px * 0.5;
  const double w = 1000.0;
  p.drawText(QRectF(x, bar.top(), w, fm.height()), Qt::AlignLeft | Qt::AlignTop, tickText(hi));
  p.drawText(QRectF(x, bar.bottom() - fm.height(), w, fm.height()), Qt::AlignLeft | Qt::AlignBottom, tickText(lo));
  p.setPen(alpha(text, 0.65));
  p.drawText(QRectF(x, bar.center().y() - fm.height() / 2, w, fm.height()), Qt::AlignLeft | Qt::AlignVCenter,
             QStringLiteral("V(x)"));
  p.restore();
}

void MazeView::paintCaption(QPainter& p, const Layout& l) const {
  QString head;
  if (snapshot_.episode >= 0) head = tr("Episode %1").arg(snapshot_.episode);
  QString tail;
  if (std::isfinite(snapshot_.episode_return)) {
    tail = tr("return %1").arg(tickText(std::round(snapshot_.episode_return * 1000.0) / 1000.0));
  }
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
  menu.addSeparator();
  menu.addAction(tr("Export PNG…"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Export PNG"), QString(), tr("PNG image (*.png)"));
    if (!path.isEmpty()) exportPng(path, 1024);
  });
  menu.exec(event->globalPos());
}

}  // namespace skygraph::app
