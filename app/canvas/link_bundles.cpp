#include "app/canvas/link_bundles.h"

#include <QHash>
#include <algorithm>
#include <cmath>

namespace skygraph::app {
namespace {

constexpr qreal kHubGap = 40;       // from a node's port column out to its hub
constexpr qreal kMinTrunk = 80;     // a shorter run between the hubs would zigzag
constexpr qreal kTrunkReach = 0.3;  // how far from each hub the shared trunk reaches
// Links within kAlike of their group's direction bundle fully, beyond kApart not at all, and
// in between partly: a fan bundles, two links from one node going up and down do not.
constexpr qreal kAlike = 20 * M_PI / 180;
constexpr qreal kApart = 60 * M_PI / 180;
// Lengths within this ratio bundle fully: a link much shorter than its group's average would
// be pulled past its own end.
constexpr qreal kLengthRatio = 0.6;

struct Hub {
  qreal edge = 0;  // the port column: rightmost source anchor, or leftmost target anchor
  qreal y_sum = 0;
  QPointF direction_sum;
  int count = 0;
  QPointF at(qreal gap) const { return {edge + gap, y_sum / count}; }
  QPointF direction() const { return direction_sum / count; }
};

qreal length(const QPointF& v) { return std::hypot(v.x(), v.y()); }

// How much a link going `own` should follow its group going `group`, from 0 to 1.
qreal compatibility(const QPointF& own, const QPointF& group) {
  const qreal lo = length(own), lg = length(group);
  if (lo < 1e-6 || lg < 1e-6) return 0;
  const qreal cosine = std::clamp(QPointF::dotProduct(own, group) / (lo * lg), -1.0, 1.0);
  const qreal by_angle = std::clamp((kApart - std::acos(cosine)) / (kApart - kAlike), 0.0, 1.0);
  const qreal by_length = std::min(1.0, std::min(lo, lg) / std::max(lo, lg) / kLengthRatio);
  return by_angle * by_length;
}

QPointF lerp(const QPointF& a, const QPointF& b, qreal t) { return a + (b - a) * t; }

using HubKey = QPair<quintptr, bool>;  // a node and a kind

QPointF unit(const QPointF& v) {
  const qreal l = length(v);
  return l < 1e-9 ? QPointF(1, 0) : v / l;
}

// A cubic from `a` leaving along `ta` to `b` arriving along `tb` (unit tangents), its handles a
// third of the way, so that consecutive pieces with equal tangents join smoothly.
void cubicAlong(QPainterPath& p, const QPointF& a, const QPointF& ta, const QPointF& b,
                const QPointF& tb) {
  const qreal reach = length(b - a) / 3;
  p.cubicTo(a + ta * reach, b - tb * reach, b);
}

}  // namespace

bool bundles(const QPointF& a, const QPointF& b) {
  return b.x() - a.x() >= 2 * kHubGap + kMinTrunk;
}

std::vector<std::optional<BundleRoute>> bundleRoutes(const std::vector<BundleInput>& links) {
  std::vector<std::optional<BundleRoute>> routes(links.size());
  QHash<HubKey, Hub> sources, targets;
  sources.reserve(qsizetype(links.size()));
  targets.reserve(qsizetype(links.size()));
  for (const BundleInput& l : links) {
    if (!bundles(l.from, l.to)) continue;
    Hub& s = sources[HubKey(l.from_node, l.event)];
    s.edge = s.count ? std::max(s.edge, l.from.x()) : l.from.x();
    s.y_sum += l.from.y();
    ++s.count;
    Hub& t = targets[HubKey(l.to_node, l.event)];
    t.edge = t.count ? std::min(t.edge, l.to.x()) : l.to.x();
    t.y_sum += l.to.y();
    ++t.count;
  }
  // Where each group goes on average, hub to hub.
  for (const BundleInput& l : links) {
    if (!bundles(l.from, l.to)) continue;
    Hub& s = sources[HubKey(l.from_node, l.event)];
    Hub& t = targets[HubKey(l.to_node, l.event)];
    const QPointF run = t.at(-kHubGap) - s.at(kHubGap);
    s.direction_sum += run;
    t.direction_sum -= run;
  }
  for (size_t i = 0; i < links.size(); ++i) {
    const BundleInput& l = links[i];
    if (!bundles(l.from, l.to)) continue;
    const Hub& s = sources[HubKey(l.from_node, l.event)];
    const Hub& t = targets[HubKey(l.to_node, l.event)];
    const QPointF s_hub = s.at(kHubGap), t_hub = t.at(-kHubGap);
    if (t_hub.x() - s_hub.x() < kMinTrunk) continue;
    // Each end is pulled from the link's own straight course towards its group's, as far as
    // the two agree.
    const QPointF own_s(s_hub.x(), l.from.y()), own_t(t_hub.x(), l.to.y());
    const QPointF own = own_t - own_s, run = t_hub - s_hub;
    const qreal ws = compatibility(run, s.direction());
    const qreal wt = compatibility(-run, t.direction());
    BundleRoute r;
    r.source_hub = lerp(own_s, s_hub, ws);
    r.source_trunk = lerp(own_s + own * kTrunkReach, s_hub + s.direction() * kTrunkReach, ws);
    r.target_hub = lerp(own_t, t_hub, wt);
    r.target_trunk = lerp(own_t - own * kTrunkReach, t_hub + t.direction() * kTrunkReach, wt);
    routes[i] = r;
  }
  return routes;
}

QPainterPath bundledPath(const QPointF& a, const QPointF& b, const BundleRoute& r) {
  // Horizontal through the hubs, so that the links of a bundle gather there side by side, and
  // straight along the trunk between, where a bundle's links are one line.
  const QPointF across(1, 0);
  const QPointF trunk = unit(r.target_trunk - r.source_trunk);
  QPainterPath p(a);
  cubicAlong(p, a, across, r.source_hub, across);
  cubicAlong(p, r.source_hub, across, r.source_trunk, trunk);
  p.lineTo(r.target_trunk);
  cubicAlong(p, r.target_trunk, trunk, r.target_hub, across);
  cubicAlong(p, r.target_hub, across, b, across);
  return p;
}

}  // namespace skygraph::app
