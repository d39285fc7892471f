#include "stream/node_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

namespace pbpr::stream {

namespace {

// The face of a cell a surface crossing it covers: the two largest extents.
double cellFace(const Bounds& box) {
  glm::vec3 e = box.max - box.min;
  float a[3] = {e.x, e.y, e.z};
  std::sort(a, a + 3);
  return std::max(static_cast<double>(a[1]) * a[2], 1e-30);
}

float distanceToBox(const Bounds& box, const glm::vec3& p) {
  const glm::vec3 d = glm::max(glm::max(box.min - p, p - box.max), glm::vec3(0.0f));
  return glm::length(d);
}

// Points per unit area the view asks for at the box's nearest point, times
// `scale` (the budget's); infinite where every point is wanted.
double targetDensity(const Bounds& box, const LodView& view, double scale) {
  constexpr double kAll = std::numeric_limits<double>::infinity();
  if (view.pointsPerPixel <= 0.0f) return kAll;
  const double d = std::max(distanceToBox(box, view.eye), view.nearPlane);
  const double footprint = d * view.footprintPerDistance;
  if (!(footprint > 0.0)) return kAll;
  return view.pointsPerPixel * scale / (footprint * footprint);
}

// The points the density rule takes of a wanted node (as selectPoints()
// takes of a chunk).
double pointsTaken(const NodeFacts& n, const LodView& view, double scale) {
  if (boxOutsideView(n.box, view.viewProjection)) return 0.0;
  const double all = static_cast<double>(n.points);
  if (!(n.density > 0.0f)) return all;
  return std::min(all, all * targetDensity(n.box, view, scale) / n.density);
}

struct Wanted {
  std::vector<std::uint32_t> order;  // breadth first: depth never decreases
  std::vector<double> need;          // target over the parent's cumulative density
};

// The nodes whose parent's points leave fewer than the view asks for at
// the node, breadth first from the root.
Wanted wantedNodes(const std::vector<NodeFacts>& facts, const LodView& view, double scale) {
  Wanted w;
  w.order.push_back(0);
  w.need.push_back(std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < w.order.size(); ++k) {
    const NodeFacts& n = facts[w.order[k]];
    for (std::uint32_t c : n.children) {
      const NodeFacts& child = facts[c];
      if (child.points == 0 && child.children.empty()) continue;
      if (boxOutsideView(child.box, view.viewProjection)) continue;
      const double target = targetDensity(child.box, view, scale);
      if (!(n.cumulative < target)) continue;
      w.order.push_back(c);
      w.need.push_back(n.cumulative > 0.0 ? target / n.cumulative
                                          : std::numeric_limits<double>::infinity());
    }
  }
  return w;
}

// The longest prefix of `w` (ordered by depth, then need, then key) that
// holds at most `maxPoints` points; the root always.
void capPoints(const std::vector<NodeFacts>& facts, std::uint64_t maxPoints, Wanted& w,
               NodeSelection& out) {
  std::vector<std::size_t> rank(w.order.size());
  std::iota(rank.begin(), rank.end(), std::size_t{0});
  std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) {
    const NodeFacts& na = facts[w.order[a]];
    const NodeFacts& nb = facts[w.order[b]];
    if (na.key.depth != nb.key.depth) return na.key.depth < nb.key.depth;
    if (w.need[a] != w.need[b]) return w.need[a] > w.need[b];
    return keyBefore(na.key, nb.key);
  });
  std::uint64_t held = 0;
  std::vector<std::uint32_t> kept;
  for (std::size_t r : rank) {
    const std::uint64_t points = facts[w.order[r]].points;
    if (!kept.empty() && maxPoints > 0 && held + points > maxPoints) {
      out.capped = true;
      break;
    }
    held += points;
    kept.push_back(w.order[r]);
  }
  w.order = std::move(kept);
  out.points = held;
}

}  // namespace

bool keyBefore(const NodeKey& a, const NodeKey& b) {
  return std::tie(a.depth, a.z, a.y, a.x) < std::tie(b.depth, b.z, b.y, b.x);
}

std::vector<NodeFacts> nodeFacts(const std::vector<NodeInfo>& nodes, float rootDensity) {
  std::vector<NodeFacts> facts(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    NodeFacts& f = facts[i];
    f.key = nodes[i].key;
    f.box = nodes[i].box;
    f.points = nodes[i].points;
    f.subtree = nodes[i].points;
    f.parent = nodes[i].parent;
    if (f.parent >= 0)
      facts[static_cast<std::size_t>(f.parent)].children.push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = nodes.size(); i-- > 1;)
    if (facts[i].parent >= 0)
      facts[static_cast<std::size_t>(facts[i].parent)].subtree += facts[i].subtree;
  if (facts.empty()) return facts;
  // The root's measured density over its points per face: how much of a
  // cell's face the surface covers, taken to hold at every depth.
  const double rootPerFace = static_cast<double>(facts[0].points) / cellFace(facts[0].box);
  const double surfaceShare =
      rootDensity > 0.0f && rootPerFace > 0.0 ? rootDensity / rootPerFace : 1.0;
  for (std::size_t i = 0; i < facts.size(); ++i) {
    NodeFacts& f = facts[i];
    f.density = static_cast<float>(surfaceShare * static_cast<double>(f.points) / cellFace(f.box));
    f.cumulative =
        f.density + (f.parent >= 0 ? facts[static_cast<std::size_t>(f.parent)].cumulative : 0.0);
  }
  return facts;
}

double estimatedSamplingInterval(const std::vector<NodeFacts>& facts) {
  std::vector<std::pair<double, double>> leaves;  // cumulative density, points
  double total = 0.0;
  for (const NodeFacts& f : facts) {
    if (!f.children.empty() || f.points == 0 || !(f.cumulative > 0.0)) continue;
    leaves.emplace_back(f.cumulative, static_cast<double>(f.points));
    total += static_cast<double>(f.points);
  }
  if (leaves.empty()) return 0.0;
  std::sort(leaves.begin(), leaves.end());
  double below = 0.0;
  double density = leaves.back().first;
  for (const auto& [d, points] : leaves) {
    below += points;
    if (below >= 0.5 * total) {
      density = d;
      break;
    }
  }
  // Uniform points of density D: half of them have a neighbour nearer than
  // r where exp(-pi r^2 D) = 1/2.
  return std::sqrt(std::log(2.0) / (3.14159265358979 * density));
}

NodeSelection selectNodes(const std::vector<NodeFacts>& facts, const LodView& view,
                          std::uint64_t maxPoints) {
  NodeSelection out;
  if (facts.empty()) return out;
  Wanted w = wantedNodes(facts, view, 1.0);
  if (view.budget > 0) {
    double wanted = 0.0;
    for (std::uint32_t n : w.order) wanted += pointsTaken(facts[n], view, 1.0);
    if (wanted > static_cast<double>(view.budget))
      w = wantedNodes(facts, view, static_cast<double>(view.budget) / wanted);
  }
  capPoints(facts, maxPoints, w, out);
  std::vector<char> in(facts.size(), 0);
  for (std::uint32_t n : w.order) in[n] = 1;
  out.nodes = std::move(w.order);
  std::sort(out.nodes.begin(), out.nodes.end(), [&](std::uint32_t a, std::uint32_t b) {
    return keyBefore(facts[a].key, facts[b].key);
  });
  out.beyond.reserve(out.nodes.size());
  for (std::uint32_t n : out.nodes) {
    std::uint64_t beyond = 0;
    for (std::uint32_t c : facts[n].children)
      if (!in[c]) beyond += facts[c].subtree;
    out.beyond.push_back(beyond);
  }
  return out;
}

}  // namespace pbpr::stream
