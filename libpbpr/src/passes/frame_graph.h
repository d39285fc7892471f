#pragma once
// The frame as a list of passes over typed resources, in the manner of
// Filament's FrameGraph:
//
//   auto depth = graph.create<NearestDepth>("nearest-depth", bufferDesc);
//   graph.pass("visibility", [&](Builder& b) { b.read(points); b.write(depth); },
//              [=](const Resources& r) { accumulate.visibility(r.get(points), r.get(depth)); });
//
// A resource is imported (the cloud, the selection, the anchors, the image:
// named objects that exist before the frame) or created from a description
// (TargetDesc: size, format, samples), in which case the graph makes it from
// a TargetPool when the first pass that runs needs it, and the pool keeps it
// for the next frame. A pass declares in its setup what it reads and
// writes, and its run gets back exactly those (Resources::get throws for
// anything else). Declaring checks the order: a pass reads only what was
// imported or written before it. Running drops the passes whose results no
// output needs, runs the rest in order, times each (PassProfiler) and, with
// GL checks on (pbpr::setGlErrorChecks, PBPR_GL_CHECKS), fails a pass that
// bound a resource of the graph it did not declare (gl::BindingRecord).
// A pass declared `onDemand` that nothing in the frame reads is not run
// but kept (deferred()): the supersampled screen's AOVs, reduced when
// Renderer::readAov first asks.

#include <cstddef>
#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <type_traits>
#include <typeindex>
#include <vector>

#include "gl/objects.h"
#include "passes/profiler.h"

namespace pbpr {

/// What the graph makes a transient target from. `format`: the colour
/// format of a single-target framebuffer (0 for the targets whose formats
/// their type fixes); `samples`: 1, the targets are single-sampled
/// (supersampling draws them larger, EibprSettings::ssaa); `depth`: with a
/// depth attachment.
struct TargetDesc {
  glm::ivec2 size{0};
  GLenum format = 0;
  int samples = 1;
  bool depth = true;
  bool operator==(const TargetDesc& o) const {
    return size == o.size && format == o.format && samples == o.samples && depth == o.depth;
  }
};

/// A resource of one frame graph; T says what Resources::get gives back.
template <typename T>
struct Handle {
  static constexpr std::size_t kNone = ~std::size_t(0);
  std::size_t index = kNone;
  bool valid() const { return index != kNone; }
};

struct PointSelection;

/// How the graph makes a transient target of type T: from its size, unless
/// specialised (here and in passes/cluster_buffer.h).
template <typename T>
std::unique_ptr<T> makeTarget(const TargetDesc& desc) {
  return std::make_unique<T>(desc.size.x, desc.size.y);
}
/// A framebuffer of one colour attachment of `desc.format`.
template <>
std::unique_ptr<gl::Framebuffer> makeTarget(const TargetDesc& desc);

/// The GL objects of a resource, which only the passes that declare it may
/// bind (an overload for each type a graph holds: here and beside the types).
void listGlNames(const gl::Framebuffer& resource, std::vector<gl::ObjectName>& out);
void listGlNames(const cv::Mat& resource, std::vector<gl::ObjectName>& out);
void listGlNames(const PointSelection& resource, std::vector<gl::ObjectName>& out);

/// The transient targets, kept from frame to frame: a frame that declares a
/// target of the same name and description as the last gets the same one.
/// What a frame does not declare is freed at its end.
class TargetPool {
 public:
  /// The target `name` of type T and `desc`, (re)made when either differs.
  template <typename T>
  T& acquire(const std::string& name, const TargetDesc& desc);
  /// The target `name` if the pool holds one of type T; else null.
  template <typename T>
  T* find(const std::string& name) const;
  /// Frees the targets whose names are not in `kept`.
  void keepOnly(const std::vector<std::string>& kept);
  /// How many targets were made since the pool was (the reuse test).
  int allocations() const { return allocations_; }
  bool empty() const { return entries_.empty(); }

 private:
  struct Entry {
    std::string name;
    std::type_index type;
    TargetDesc desc;
    std::shared_ptr<void> object;
  };
  std::vector<Entry> entries_;
  int allocations_ = 0;
};

class FrameGraph;

/// A pass's setup: what it reads and writes (b.read(a, b).write(c)).
class Builder {
 public:
  template <typename... T>
  Builder& read(Handle<T>... h) {
    (readIndex(h.index), ...);
    return *this;
  }
  template <typename... T>
  Builder& write(Handle<T>... h) {
    (writeIndex(h.index), ...);
    return *this;
  }

 private:
  friend class FrameGraph;
  Builder(FrameGraph& graph, std::size_t pass) : graph_(graph), pass_(pass) {}
  void readIndex(std::size_t resource);
  void writeIndex(std::size_t resource);
  FrameGraph& graph_;
  std::size_t pass_;
};

/// A pass's run: the resources it declared, resolved.
class Resources {
 public:
  /// Throws Error (a bug in the pipeline) naming the pass and the resource
  /// when the pass did not declare `h`.
  template <typename T>
  T& get(Handle<T> h) const {
    return *static_cast<T*>(resolve(h.index));
  }

 private:
  friend class FrameGraph;
  void* resolve(std::size_t resource) const;
  std::string pass_;
  std::vector<std::size_t> declared_;
  std::vector<void*> objects_;      // by resource index
  std::vector<std::string> names_;  // by resource index
};

class FrameGraph {
 public:
  using Setup = std::function<void(Builder&)>;
  using Run = std::function<void(const Resources&)>;

  explicit FrameGraph(TargetPool& pool) : pool_(pool) {}

  /// A resource that exists before the frame.
  template <typename T>
  Handle<T> import(std::string name, T& resource);
  /// A transient target, made from the pool when a pass that runs needs it.
  /// Throws Error for a description of more than one sample.
  template <typename T>
  Handle<T> create(std::string name, const TargetDesc& desc);
  /// A resource the frame must leave (what the caller reads afterwards):
  /// the passes writing it, and what they read, are never dropped.
  template <typename T>
  void output(Handle<T> h) {
    outputs_.push_back(h.index);
  }
  /// Adds the next pass. Throws Error (a bug in the pipeline, not in the
  /// input) when it reads a resource nothing before it provides.
  void pass(std::string name, const Setup& setup, Run run, bool onDemand = false);

  /// Runs the passes that contribute to an output, in order; the profiler
  /// marks each under its name. Frees the pool's targets this graph did not
  /// declare.
  void execute(PassProfiler& profiler);
  /// The on-demand pass writing `h` that execute() left out, ready to run
  /// (with the same checks) until the pool's next frame, which may remake
  /// its targets; an empty function when it ran or there is none.
  template <typename T>
  std::function<void()> deferred(Handle<T> h) const {
    return deferredWriter(h.index);
  }
  /// The realised object of `h` after execute(), or null.
  template <typename T>
  T* resolved(Handle<T> h) const {
    return static_cast<T*>(resources_.at(h.index).object);
  }

  struct Pass {
    std::string name;
    std::vector<std::size_t> reads;
    std::vector<std::size_t> writes;
    Run run;
    bool onDemand = false;
    bool culled = false;
    double ms = -1.0;  ///< its time when profiled
  };
  /// The passes as declared (after execute(): which were dropped).
  const std::vector<Pass>& passes() const { return passes_; }
  /// The frame as it ran, a pass a line: "name: reads a, b -> writes c",
  /// its time when profiled, the dropped ones marked.
  std::string describe() const;

 private:
  friend class Builder;
  struct Resource {
    std::string name;
    bool imported = false;
    void* object = nullptr;
    std::function<void*()> realise;  ///< transient: from the pool (which outlives the graph)
    void (*listNames)(const void*, std::vector<gl::ObjectName>&) = nullptr;
  };
  template <typename T>
  static void namesOf(const void* object, std::vector<gl::ObjectName>& out) {
    listGlNames(*static_cast<const T*>(object), out);
  }
  template <typename T>
  Handle<T> add(Resource r);
  bool provided(std::size_t resource) const;
  void cull();
  static Resources resourcesOf(const Pass& pass, std::vector<Resource>& all);
  static void runChecked(const Pass& pass, const Resources& resources,
                         const std::vector<Resource>& all);
  std::function<void()> deferredWriter(std::size_t resource) const;
  [[noreturn]] static void throwMultisampled(const std::string& name, int samples);

  TargetPool& pool_;
  std::vector<Resource> resources_;
  std::vector<std::size_t> outputs_;
  std::vector<Pass> passes_;
};

// ---- templates -----------------------------------------------------------------

template <typename T>
T& TargetPool::acquire(const std::string& name, const TargetDesc& desc) {
  for (Entry& e : entries_) {
    if (e.name != name) continue;
    if (e.type != std::type_index(typeid(T)) || !(e.desc == desc)) {
      e.object.reset();  // the old one first: two of a size need not fit at once
      e.object = std::shared_ptr<T>(makeTarget<T>(desc));
      e.type = std::type_index(typeid(T));
      e.desc = desc;
      ++allocations_;
    }
    return *static_cast<T*>(e.object.get());
  }
  entries_.push_back(
      Entry{name, std::type_index(typeid(T)), desc, std::shared_ptr<T>(makeTarget<T>(desc))});
  ++allocations_;
  return *static_cast<T*>(entries_.back().object.get());
}

template <typename T>
T* TargetPool::find(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name && e.type == std::type_index(typeid(T)))
      return static_cast<T*>(e.object.get());
  return nullptr;
}

template <typename T>
Handle<T> FrameGraph::add(Resource r) {
  r.listNames = &namesOf<std::remove_const_t<T>>;
  resources_.push_back(std::move(r));
  return Handle<T>{resources_.size() - 1};
}

template <typename T>
Handle<T> FrameGraph::import(std::string name, T& resource) {
  Resource r;
  r.name = std::move(name);
  r.imported = true;
  r.object = const_cast<std::remove_const_t<T>*>(&resource);
  return add<T>(std::move(r));
}

template <typename T>
Handle<T> FrameGraph::create(std::string name, const TargetDesc& desc) {
  if (desc.samples != 1) throwMultisampled(name, desc.samples);
  Resource r;
  r.name = name;
  r.realise = [pool = &pool_, name, desc]() -> void* { return &pool->acquire<T>(name, desc); };
  return add<T>(std::move(r));
}

}  // namespace pbpr
