#pragma once
// pbpr-batch render: one frame of INPUT to an image file. Also what render
// and turntable share: the frame options (RenderArgs) and the style they
// resolve to.

#include <pbpr/eibpr.h>
#include <pbpr/renderer.h>
#include <pbpr/style.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.h"

namespace pbpr::cli {

struct RenderArgs {
  InputArgs input;
  std::string output;
  int width = 512;
  int height = 512;
  std::string eye, target, up;
  std::string upAxis = "auto";  ///< --up-axis: Renderer::setUpAxis
  float fov = 40.0f;
  float pointSize = 5.0f;
  std::string backend;
  std::string effect = "painterly";
  std::string aov = "color";
  std::string style = "default";
  /// A style object's JSON text that stands for `style` when it is set (a
  /// camera path's own style); `styleSource` names it in errors.
  std::string styleJson;
  std::string styleSource;
  std::vector<std::string> sets;
  std::uint32_t seed = 1;
  const CLI::App* cmd = nullptr;  ///< to tell options given from defaults
  EibprSettings eibpr;
  std::string normals = "pca";
  std::string surface = "hybrid";
  std::string pointPath = "auto";
  std::string light = "key";
  std::string color = "auto";
  std::string colormap = "turbo";
  std::string colorRange = "2,98";
  std::string colorValues = "0,0";
  std::string elevationAxis = "z";
  std::string strokes = "anchored";  ///< --strokes: painterly.placement
  std::string background;            ///< --background R,G,B or transparent
  std::string paletteFrom;           ///< --palette-from: painterly.palette.image
  int tileSize = 0;                  ///< --tile-size: 0, tiles only beyond the GL limits
  bool stats = false;
  bool explain = false;     ///< --explain: the frame graph as it ran, on stderr
  std::string memoryLimit;  ///< --memory-limit: a streamed input's (empty: the default)
};

/// INPUT as the frames take it: one .copc.laz is streamed (each frame waits
/// for the nodes it selects, within --memory-limit), anything else is
/// loaded whole.
struct InputCloud {
  PointCloud whole;
  std::shared_ptr<StreamedCloud> streamed;
  std::uint64_t points() const { return streamed ? streamed->points() : whole.size(); }
  /// Hands it to the renderer (the whole cloud moved in: no copy).
  void into(Renderer& renderer);
};
InputCloud loadInputCloud(const RenderArgs& args, bool quiet, bool progress);

/// The settings of a frame: the style first, then the options given on the
/// command line, then --set overrides, then --seed; validated.
Style resolveStyle(const RenderArgs& args);

/// Runs `render`; returns the exit code (usage and runtime errors throw).
int runRender(RenderArgs args);

/// A frame as render and turntable draw it (`args` resolved: its eibpr is
/// the style's): in one piece, or in tiles when --tile-size asks or the
/// image is beyond the context's render targets; the colour in
/// Frame::color, the AOVs asked for in Frame::aovs, in their order.
Frame drawFrame(Renderer& renderer, const Camera& camera, const RenderArgs& args,
                const Style& style, const std::vector<Aov>& aovs);

/// --background transparent writes alpha, which only some formats hold:
/// a usage error for any other output (JPEG, BMP, ...), naming it.
void checkAlphaOutput(const std::string& path);

/// The --background option's validator: R,G,B in [0, 1] or transparent.
CLI::Validator backgroundValidator();

}  // namespace pbpr::cli
