#include "passes/frame_graph.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "gl/check.h"

namespace pbpr {

template <>
std::unique_ptr<gl::Framebuffer> makeTarget(const TargetDesc& desc) {
  return std::make_unique<gl::Framebuffer>(desc.size.x, desc.size.y,
                                           std::initializer_list<GLenum>{desc.format}, desc.depth);
}

void listGlNames(const gl::Framebuffer& fb, std::vector<gl::ObjectName>& out) {
  if (!fb) return;
  out.push_back({gl::ObjectKind::Framebuffer, fb.id()});
  for (std::size_t i = 0; i < fb.colorCount(); ++i)
    out.push_back({gl::ObjectKind::Texture, fb.color(i).id()});
}

void listGlNames(const cv::Mat&, std::vector<gl::ObjectName>&) {}
void listGlNames(const PointSelection&, std::vector<gl::ObjectName>&) {}

// ---- the pool ------------------------------------------------------------------

void TargetPool::keepOnly(const std::vector<std::string>& kept) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [&](const Entry& e) {
                                  return std::find(kept.begin(), kept.end(), e.name) == kept.end();
                                }),
                 entries_.end());
}

// ---- declaring -----------------------------------------------------------------

namespace {
bool contains(const std::vector<std::size_t>& v, std::size_t r) {
  return std::find(v.begin(), v.end(), r) != v.end();
}

const char* kindName(gl::ObjectKind kind) {
  switch (kind) {
    case gl::ObjectKind::Texture: return "texture";
    case gl::ObjectKind::Buffer: return "buffer";
    case gl::ObjectKind::Framebuffer: return "framebuffer";
    case gl::ObjectKind::Renderbuffer: return "renderbuffer";
    case gl::ObjectKind::Program: return "program";
    case gl::ObjectKind::VertexArray: return "vertex array";
    case gl::ObjectKind::Query: return "query";
  }
  return "object";
}
}  // namespace

void FrameGraph::throwMultisampled(const std::string& name, int samples) {
  throw Error("frame graph: target '" + name + "' asks for " + std::to_string(samples) +
              " samples; the graph's targets are single-sampled (supersampling draws them larger)");
}

bool FrameGraph::provided(std::size_t resource) const {
  if (resources_[resource].imported) return true;
  // Every pass but the last, the one being declared.
  return std::any_of(passes_.begin(), passes_.end() - 1,
                     [&](const Pass& p) { return contains(p.writes, resource); });
}

void Builder::readIndex(std::size_t resource) {
  FrameGraph::Pass& pass = graph_.passes_[pass_];
  if (resource >= graph_.resources_.size())
    throw Error("frame graph: pass '" + pass.name + "' reads a resource of another graph");
  if (!graph_.provided(resource)) {
    throw Error("frame graph: pass '" + pass.name + "' reads " + graph_.resources_[resource].name +
                ", which no earlier pass writes");
  }
  pass.reads.push_back(resource);
}

void Builder::writeIndex(std::size_t resource) {
  FrameGraph::Pass& pass = graph_.passes_[pass_];
  if (resource >= graph_.resources_.size())
    throw Error("frame graph: pass '" + pass.name + "' writes a resource of another graph");
  pass.writes.push_back(resource);
}

void FrameGraph::pass(std::string name, const Setup& setup, Run run, bool onDemand) {
  passes_.push_back(Pass{std::move(name), {}, {}, std::move(run), onDemand});
  Builder builder(*this, passes_.size() - 1);
  try {
    setup(builder);
  } catch (...) {
    passes_.pop_back();
    throw;
  }
}

// ---- running -------------------------------------------------------------------

void* Resources::resolve(std::size_t resource) const {
  if (resource < objects_.size() && contains(declared_, resource)) return objects_[resource];
  throw Error("frame graph: pass '" + pass_ + "' gets " +
              (resource < names_.size() ? names_[resource] : std::string("a resource")) +
              ", which it does not declare (read or write it in its setup)");
}

void FrameGraph::cull() {
  // Backwards from the outputs: a pass is needed when it writes something
  // needed after it. Its write is then the one that counts (an earlier
  // writer of the same resource is needed only if something reads it in
  // between), and what it reads is needed before it.
  std::vector<std::size_t> needed = outputs_;
  for (auto p = passes_.rbegin(); p != passes_.rend(); ++p) {
    const bool useful = std::any_of(p->writes.begin(), p->writes.end(),
                                    [&](std::size_t r) { return contains(needed, r); });
    p->culled = !useful;
    if (!useful) continue;
    for (std::size_t r : p->writes)
      needed.erase(std::remove(needed.begin(), needed.end(), r), needed.end());
    needed.insert(needed.end(), p->reads.begin(), p->reads.end());
  }
}

Resources FrameGraph::resourcesOf(const Pass& pass, std::vector<Resource>& all) {
  Resources r;
  r.pass_ = pass.name;
  r.objects_.assign(all.size(), nullptr);
  r.names_.reserve(all.size());
  for (const Resource& res : all) r.names_.push_back(res.name);
  r.declared_ = pass.reads;
  r.declared_.insert(r.declared_.end(), pass.writes.begin(), pass.writes.end());
  for (std::size_t i : r.declared_) {
    Resource& res = all[i];
    if (!res.object && res.realise) res.object = res.realise();
    r.objects_[i] = res.object;
  }
  return r;
}

void FrameGraph::runChecked(const Pass& pass, const Resources& resources,
                            const std::vector<Resource>& all) {
  if (!gl::gChecksEnabled.load(std::memory_order_relaxed)) {
    pass.run(resources);
    return;
  }
  gl::BindingRecord record;
  pass.run(resources);
  std::vector<gl::ObjectName> names;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!all[i].object || contains(resources.declared_, i)) continue;
    names.clear();
    all[i].listNames(all[i].object, names);
    for (const gl::ObjectName& bound : record.names()) {
      if (std::find(names.begin(), names.end(), bound) == names.end()) continue;
      throw Error("frame graph: pass '" + pass.name + "' binds " + all[i].name + " (" +
                  kindName(bound.kind) + " " + std::to_string(bound.id) +
                  "), which it does not declare: read or write it in its setup");
    }
  }
}

void FrameGraph::execute(PassProfiler& profiler) {
  cull();
  for (Pass& p : passes_) {
    if (p.culled) continue;
    runChecked(p, resourcesOf(p, resources_), resources_);
    p.ms = profiler.mark(p.name.c_str());
  }
  std::vector<std::string> declared;
  for (const Resource& r : resources_)
    if (!r.imported) declared.push_back(r.name);
  pool_.keepOnly(declared);
}

std::function<void()> FrameGraph::deferredWriter(std::size_t resource) const {
  for (auto p = passes_.rbegin(); p != passes_.rend(); ++p) {
    if (!contains(p->writes, resource)) continue;
    if (!p->onDemand || !p->culled) return {};
    // Copies: the graph is gone when it runs; the transients' pool is not.
    // The frame's own imports (its selection, its image) are gone too: of
    // those, only the pass's own declared ones are kept.
    std::vector<Resource> all = resources_;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all[i].imported && !contains(p->reads, i) && !contains(p->writes, i))
        all[i].object = nullptr;
    return [pass = *p, all]() mutable { runChecked(pass, resourcesOf(pass, all), all); };
  }
  return {};
}

std::string FrameGraph::describe() const {
  auto list = [this](const std::vector<std::size_t>& v) {
    std::string s;
    for (std::size_t r : v) s += (s.empty() ? "" : ", ") + resources_[r].name;
    return s.empty() ? std::string("-") : s;
  };
  std::string out;
  for (const Pass& p : passes_) {
    std::string time;
    if (p.ms >= 0.0) {
      char text[32];
      std::snprintf(text, sizeof text, " (%.2f ms)", p.ms);
      time = text;
    }
    const char* dropped = !p.culled ? "" : p.onDemand ? " (deferred: run when read)" : " (dropped)";
    out += p.name + ": " + list(p.reads) + " -> " + list(p.writes) + time + dropped + "\n";
  }
  return out;
}

}  // namespace pbpr
