#include "app/canvas/auto_layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace skygraph::app {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr int kSweeps = 12;
// Counting crossings is quadratic in the links between two columns; past this many the sweeps
// run without keeping the best order, which is still far better than none.
constexpr size_t kMaxCountedEdges = 4000;

bool valid(const LayoutEdge& e, int n) {
  return e.from >= 0 && e.to >= 0 && e.from < n && e.to < n && e.from != e.to;
}

// The data links that keep the graph acyclic: a depth-first search in index order drops each
// link back to a node still on its path, so the same graph always loses the same links.
std::vector<bool> acyclicDataEdges(int n, const std::vector<LayoutEdge>& edges) {
  std::vector<std::vector<int>> out(n);
  for (size_t i = 0; i < edges.size(); ++i)
    if (edges[i].data && valid(edges[i], n)) out[edges[i].from].push_back(int(i));
  std::vector<bool> keep(edges.size(), false);
  std::vector<int> state(n, 0);  // 0 unseen, 1 on the path, 2 done
  for (int root = 0; root < n; ++root) {
    if (state[root]) continue;
    // Iterative, as a chain of thousands of nodes would overflow the stack.
    std::vector<std::pair<int, size_t>> stack{{root, 0}};
    state[root] = 1;
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next == out[v].size()) {
        state[v] = 2;
        stack.pop_back();
        continue;
      }
      const int ei = out[v][next++];
      const int w = edges[ei].to;
      if (state[w] == 1) continue;  // back link: closes a cycle
      keep[ei] = true;
      if (state[w] == 0) {
        state[w] = 1;
        stack.push_back({w, 0});
      }
    }
  }
  return keep;
}

double normalized(int index, size_t count) {
  return (index + 0.5) / double(std::max<size_t>(count, 1));
}

long crossings(const std::vector<std::vector<int>>& columns, const std::vector<int>& layer,
               const std::vector<int>& order, const std::vector<LayoutEdge>& edges, int n) {
  std::vector<std::vector<std::pair<int, int>>> between(columns.size());
  size_t total = 0;
  for (const LayoutEdge& e : edges) {
    if (!valid(e, n)) continue;
    int a = e.from, b = e.to;
    if (layer[a] > layer[b]) std::swap(a, b);
    if (layer[b] != layer[a] + 1) continue;
    between[layer[a]].push_back({order[a], order[b]});
    ++total;
  }
  if (total > kMaxCountedEdges) return -1;
  long count = 0;
  for (const auto& pairs : between)
    for (size_t i = 0; i < pairs.size(); ++i)
      for (size_t j = i + 1; j < pairs.size(); ++j)
        if ((pairs[i].first - pairs[j].first) * (pairs[i].second - pairs[j].second) < 0) ++count;
  return count;
}

// Stacks one column's nodes in order, each as near its wanted top as the ones above allow.
void stack(const std::vector<int>& column, const std::vector<double>& wanted,
           const std::vector<QSizeF>& sizes, double gap, std::vector<double>& y) {
  double cursor = -std::numeric_limits<double>::infinity();
  for (int v : column) {
    double top = std::isnan(wanted[v]) ? (std::isinf(cursor) ? 0.0 : cursor) : wanted[v];
    top = std::max(top, cursor);
    y[v] = top;
    cursor = top + sizes[v].height() + gap;
  }
  // Stacking only ever pushes down; lifting the column by the mean push centres it on what it
  // wanted instead of hanging below it.
  double push = 0;
  int counted = 0;
  for (int v : column)
    if (!std::isnan(wanted[v])) {
      push += y[v] - wanted[v];
      ++counted;
    }
  if (counted)
    for (int v : column) y[v] -= push / counted;
}

}  // namespace

std::vector<int> layoutLayers(int n, const std::vector<LayoutEdge>& edges) {
  const std::vector<bool> keep = acyclicDataEdges(n, edges);
  std::vector<std::vector<int>> succ(n), pred(n);
  std::vector<bool> has_data(n, false);
  for (size_t i = 0; i < edges.size(); ++i) {
    if (!keep[i]) continue;
    succ[edges[i].from].push_back(edges[i].to);
    pred[edges[i].to].push_back(edges[i].from);
    has_data[edges[i].from] = has_data[edges[i].to] = true;
  }
  // Kahn's order, smallest index first, so that ties break the same way every time.
  std::vector<int> indegree(n), topo;
  std::priority_queue<int, std::vector<int>, std::greater<>> ready;
  for (int v = 0; v < n; ++v)
    if ((indegree[v] = int(pred[v].size())) == 0) ready.push(v);
  while (!ready.empty()) {
    const int v = ready.top();
    ready.pop();
    topo.push_back(v);
    for (int w : succ[v])
      if (--indegree[w] == 0) ready.push(w);
  }
  std::vector<int> layer(n, 0);
  for (int v : topo)
    for (int w : succ[v]) layer[w] = std::max(layer[w], layer[v] + 1);
  // A source (a constant, a sensor) belongs next to what reads it, not in the first column.
  for (auto it = topo.rbegin(); it != topo.rend(); ++it) {
    const int v = *it;
    if (!pred[v].empty() || succ[v].empty()) continue;
    int nearest = std::numeric_limits<int>::max();
    for (int w : succ[v]) nearest = std::min(nearest, layer[w]);
    layer[v] = std::max(layer[v], nearest - 1);
  }
  // A node that only listens to events (a counter of episodes) goes right of what signals it.
  // One that sends events (the episode loop) is a driver: it stays in the first column, and
  // moves nothing else either way.
  std::vector<bool> signals_out(n, false);
  for (const LayoutEdge& e : edges)
    if (!e.data && valid(e, n)) signals_out[e.from] = true;
  for (const LayoutEdge& e : edges)
    if (!e.data && valid(e, n) && !has_data[e.to] && !signals_out[e.to] && has_data[e.from])
      layer[e.to] = std::max(layer[e.to], layer[e.from] + 1);
  // No empty columns.
  std::vector<int> used(layer);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  for (int& l : layer) l = int(std::lower_bound(used.begin(), used.end(), l) - used.begin());
  return layer;
}

std::vector<QPointF> layeredLayout(const std::vector<QSizeF>& sizes,
                                   const std::vector<LayoutEdge>& edges,
                                   const LayoutOptions& options) {
  const int n = int(sizes.size());
  if (n == 0) return {};
  const std::vector<int> layer = layoutLayers(n, edges);
  const int layer_count = *std::max_element(layer.begin(), layer.end()) + 1;
  std::vector<std::vector<int>> columns(layer_count);
  for (int v = 0; v < n; ++v) columns[layer[v]].push_back(v);

  // Neighbours across columns, links of both kinds: events do not decide the column, but a
  // node still sits best near whatever it is linked to.
  std::vector<std::vector<int>> neighbours(n);
  for (const LayoutEdge& e : edges)
    if (valid(e, n) && layer[e.from] != layer[e.to]) {
      neighbours[e.from].push_back(e.to);
      neighbours[e.to].push_back(e.from);
    }

  std::vector<int> order(n);
  auto renumber = [&] {
    for (const auto& c : columns)
      for (size_t i = 0; i < c.size(); ++i) order[c[i]] = int(i);
  };
  renumber();
  auto sweep = [&](int l, bool from_left) {
    std::vector<int>& c = columns[l];
    std::vector<double> key(n);
    for (int v : c) {
      double sum = 0;
      int count = 0;
      for (int w : neighbours[v])
        if (from_left ? layer[w] < l : layer[w] > l) {
          sum += normalized(order[w], columns[layer[w]].size());
          ++count;
        }
      key[v] = count ? sum / count : normalized(order[v], c.size());
    }
    std::stable_sort(c.begin(), c.end(), [&](int a, int b) { return key[a] < key[b]; });
    for (size_t i = 0; i < c.size(); ++i) order[c[i]] = int(i);
  };
  std::vector<std::vector<int>> best = columns;
  long best_crossings = crossings(columns, layer, order, edges, n);
  for (int s = 0; s < kSweeps && best_crossings != 0; ++s) {
    if (s % 2 == 0)
      for (int l = 1; l < layer_count; ++l) sweep(l, true);
    else
      for (int l = layer_count - 2; l >= 0; --l) sweep(l, false);
    const long now = crossings(columns, layer, order, edges, n);
    if (now < 0) {
      best = columns;  // too many to count: keep the latest
    } else if (now < best_crossings) {
      best = columns;
      best_crossings = now;
    }
  }
  columns = best;
  renumber();

  std::vector<double> x(n), y(n, 0);
  double left = 0;
  for (const auto& c : columns) {
    double widest = 0;
    for (int v : c) {
      x[v] = left;
      widest = std::max(widest, sizes[v].width());
    }
    left += widest + options.column_gap;
  }

  // Left to right, each node level with what feeds it; then right to left, the nodes fed by
  // nothing level with what they feed.
  std::vector<double> wanted(n, kNone);
  for (int l = 0; l < layer_count; ++l) {
    for (int v : columns[l]) {
      double sum = 0;
      int count = 0;
      for (const LayoutEdge& e : edges)
        if (valid(e, n) && e.to == v && layer[e.from] < l) {
          sum += y[e.from] + e.from_y - e.to_y;
          ++count;
        }
      wanted[v] = count ? sum / count : kNone;
    }
    stack(columns[l], wanted, sizes, options.row_gap, y);
  }
  std::vector<bool> fed(n, false);
  for (const LayoutEdge& e : edges)
    if (valid(e, n) && layer[e.from] < layer[e.to]) fed[e.to] = true;
  for (int l = layer_count - 2; l >= 0; --l) {
    bool any = false;
    for (int v : columns[l]) {
      wanted[v] = y[v];
      if (fed[v]) continue;
      double sum = 0;
      int count = 0;
      for (const LayoutEdge& e : edges)
        if (valid(e, n) && e.from == v && layer[e.to] > l) {
          sum += y[e.to] + e.to_y - e.from_y;
          ++count;
        }
      if (count) {
        wanted[v] = sum / count;
        any = true;
      }
    }
    if (any) stack(columns[l], wanted, sizes, options.row_gap, y);
  }

  const double top = *std::min_element(y.begin(), y.end());
  std::vector<QPointF> out(n);
  for (int v = 0; v < n; ++v) out[v] = QPointF(std::round(x[v]), std::round(y[v] - top));
  return out;
}

}  // namespace skygraph::app
