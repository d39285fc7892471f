#include "passes/frame_graph.h"

#include <pbpr/error.h>

#include <algorithm>

namespace pbpr {

const char* resourceName(Resource r) {
  switch (r) {
    case Resource::Points: return "points";
    case Resource::Selection: return "selection";
    case Resource::NearestDepth: return "nearest-depth";
    case Resource::MomentSums: return "moment-sums";
    case Resource::Resolved: return "resolved";
    case Resource::Links: return "links";
    case Resource::Screen: return "screen";
    case Resource::Image: return "image";
    case Resource::Anchors: return "anchors";
    case Resource::Canvas: return "canvas";
    case Resource::OutputScreen: return "output-screen";
    case Resource::OutputCanvas: return "output-canvas";
  }
  return "unknown";
}

namespace {
bool contains(const std::vector<Resource>& v, Resource r) {
  return std::find(v.begin(), v.end(), r) != v.end();
}
}  // namespace

FrameGraph& FrameGraph::import(Resource r) {
  imports_.push_back(r);
  return *this;
}

FrameGraph& FrameGraph::output(Resource r) {
  outputs_.push_back(r);
  return *this;
}

bool FrameGraph::provided(Resource r) const {
  if (contains(imports_, r)) return true;
  return std::any_of(passes_.begin(), passes_.end(),
                     [r](const Pass& p) { return contains(p.writes, r); });
}

FrameGraph& FrameGraph::add(std::string name, std::initializer_list<Resource> reads,
                            std::initializer_list<Resource> writes, std::function<void()> run) {
  for (Resource r : reads) {
    if (!provided(r)) {
      throw Error("frame graph: pass '" + name + "' reads " + resourceName(r) +
                  ", which no earlier pass writes");
    }
  }
  passes_.push_back(Pass{std::move(name), reads, writes, std::move(run)});
  return *this;
}

void FrameGraph::execute(PassProfiler& profiler) {
  // Backwards from the outputs: a pass is needed when it writes something
  // needed after it. Its write is then the one that counts (an earlier
  // writer of the same resource is needed only if something reads it in
  // between), and what it reads is needed before it.
  std::vector<Resource> needed = outputs_;
  for (auto p = passes_.rbegin(); p != passes_.rend(); ++p) {
    const bool useful = std::any_of(p->writes.begin(), p->writes.end(),
                                    [&](Resource r) { return contains(needed, r); });
    p->culled = !useful;
    if (!useful) continue;
    for (Resource r : p->writes) needed.erase(std::remove(needed.begin(), needed.end(), r), needed.end());
    needed.insert(needed.end(), p->reads.begin(), p->reads.end());
  }
  for (Pass& p : passes_) {
    if (p.culled) continue;
    p.run();
    profiler.mark(p.name.c_str());
  }
}

std::string FrameGraph::describe() const {
  auto list = [](const std::vector<Resource>& v) {
    std::string s;
    for (Resource r : v) s += (s.empty() ? "" : ", ") + std::string(resourceName(r));
    return s.empty() ? std::string("-") : s;
  };
  std::string out;
  for (const Pass& p : passes_) {
    out += p.name + ": " + list(p.reads) + " -> " + list(p.writes) + (p.culled ? " (dropped)" : "") +
           "\n";
  }
  return out;
}

}  // namespace pbpr
