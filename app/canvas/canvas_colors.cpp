#include "app/canvas/canvas_colors.h"

#include <QHash>
#include <algorithm>
#include <cmath>

namespace skygraph::app {
namespace {

// FNV-1a rather than qHash: qHash may change between Qt versions, and a type should keep its
// color when the user upgrades.
quint32 stableHash(const QString& s) {
  quint32 h = 2166136261u;
  for (QChar c : s) {
    h ^= c.unicode();
    h *= 16777619u;
  }
  return h;
}

}  // namespace

QColor typeColor(const QString& type_name) {
  // The engine's own types get hues far apart; a hash would put some of them side by side.
  static const QHash<QString, int> known = {
      {"real", 210},         {"int", 28},       {"bool", 330},           {"string", 95},
      {"vector", 265},       {"matrix", 180},   {"real_list", 240},      {"action", 0},
      {"episode_info", 140}, {"step_info", 45}, {"episode_result", 300}, {"episode_end", 15},
  };
  if (type_name == "trigger") return QColor(110, 110, 118);
  const int hue = known.value(type_name, int(stableHash(type_name) % 360));
  // Saturated and a little dark, to stand out on a light canvas and under white text.
  return QColor::fromHsv(hue, 190, 195);
}

QColor categoryColor(const QString& category) {
  static const QHash<QString, QColor> known = {
      {"core", QColor(74, 127, 208)},      {"rl", QColor(208, 80, 80)},
      {"fa", QColor(138, 92, 200)},        {"bf", QColor(42, 161, 152)},
      {"action", QColor(224, 138, 46)},    {"sim", QColor(72, 168, 72)},
      {"util", QColor(138, 143, 153)},     {"test", QColor(184, 160, 48)},
      {"composite", QColor(192, 80, 160)},
  };
  if (auto it = known.find(category); it != known.end()) return *it;
  return QColor::fromHsv(int(stableHash(category) % 360), 150, 210);
}

namespace {

double luminance(const QColor& c) {
  auto channel = [](double v) {
    return v <= 0.03928 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * channel(c.redF()) + 0.7152 * channel(c.greenF()) + 0.0722 * channel(c.blueF());
}

}  // namespace

double contrastRatio(const QColor& a, const QColor& b) {
  const double la = luminance(a), lb = luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

QColor readableOn(const QColor& color, const QColor& background, double ratio) {
  if (contrastRatio(color, background) >= ratio) return color;
  const bool lighten = luminance(background) < 0.18;
  QColor c = color.toHsl();
  for (int step = 0; step < 64; ++step) {
    const int l = std::clamp(c.lightness() + (lighten ? 4 : -4), 0, 255);
    c.setHsl(c.hslHue(), c.hslSaturation(), l);
    if (contrastRatio(c, background) >= ratio) return c.toRgb();
    if (l == 0 || l == 255) break;
  }
  return lighten ? QColor(Qt::white) : QColor(Qt::black);
}

}  // namespace skygraph::app
