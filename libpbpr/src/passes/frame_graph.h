#pragma once
// The frame as a list of passes, each declaring by name what it reads and
// what it writes, in the manner of Filament's FrameGraph: the renderer
// declares the pipeline of design.md in one place, in order, and the graph
// checks it (every resource a pass reads was imported or written by an
// earlier pass), drops the passes whose results nobody reads, runs the rest
// in order and times each one (PassProfiler).
//
// The names are the resources of passes/cluster_buffer.h and the frame's
// inputs; the pass functions take the same resources typed, const where
// they only read.

#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "passes/profiler.h"

namespace pbpr {

enum class Resource {
  Points,        ///< the cloud on the GPU (imported)
  Selection,     ///< the LOD's ranges for this frame (imported)
  NearestDepth,  ///< step 1
  MomentSums,    ///< step 2
  Resolved,      ///< step 3: the PCA per cluster
  Links,         ///< the topology of the buffer's grid
  Screen,        ///< step 4: the shaded surface and its AOVs
  Image,         ///< the frame's image on the CPU
  Anchors,       ///< the strokes' points with their frames (imported)
  Canvas,        ///< pass two: the painting
  OutputScreen,  ///< the screen reduced to the output size (ssaa > 1)
  OutputCanvas,  ///< the canvas reduced to the output size (ssaa > 1)
};
const char* resourceName(Resource r);

class FrameGraph {
 public:
  /// A resource that exists before the frame.
  FrameGraph& import(Resource r);
  /// A resource the frame must leave (what the caller reads afterwards):
  /// the passes writing it, and what they read, are never dropped.
  FrameGraph& output(Resource r);
  /// Adds the next pass. Throws Error (a bug in the pipeline, not in the
  /// input) when it reads a resource nothing before it provides.
  FrameGraph& add(std::string name, std::initializer_list<Resource> reads,
                  std::initializer_list<Resource> writes, std::function<void()> run);

  /// Runs the passes that contribute to an output, in order; the profiler
  /// marks each under its name.
  void execute(PassProfiler& profiler);

  struct Pass {
    std::string name;
    std::vector<Resource> reads;
    std::vector<Resource> writes;
    std::function<void()> run;
    bool culled = false;
  };
  /// The passes as declared (after execute(): which were dropped).
  const std::vector<Pass>& passes() const { return passes_; }
  /// "name: reads a, b -> writes c" a line, the dropped ones marked.
  std::string describe() const;

 private:
  bool provided(Resource r) const;
  std::vector<Resource> imports_;
  std::vector<Resource> outputs_;
  std::vector<Pass> passes_;
};

}  // namespace pbpr
