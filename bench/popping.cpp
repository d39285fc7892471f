#include "popping.h"

#include <pbpr/camera.h>
#include <pbpr/coherence.h>
#include <pbpr/context.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "common/options.h"

namespace pbpr::bench {
namespace {

// Frame k of n of a dolly from the default distance to a quarter of it,
// toward the framing sphere's centre along (0, 0.35, 1), as `pbpr-batch
// paths dolly` writes it (evenly spaced here, without its ease).
Camera dollyFrame(const Renderer& renderer, float aspect, int k, int n) {
  const WorldSphere sphere = renderer.framingSphere();
  const Camera start = renderer.defaultCamera(aspect);
  const double distance = glm::length(start.eye - sphere.centre);
  const double t = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
  Camera c = start;
  c.nearPlane = c.farPlane = 0.0f;  // left to the renderer, which follows the eye
  c.target = sphere.centre;
  c.eye = sphere.centre + glm::normalize(glm::dvec3(0.0, 0.35, 1.0)) * distance * (1.0 - 0.75 * t);
  return c;
}

// The mean and largest popping share and the two jump fractions along the
// dolly of the renderer's cloud. The every-point frame is drawn with the
// LOD frame's s and gamma, so that the two differ only in the points.
Popping measureDolly(Renderer& renderer, const std::string& model, int frames,
                     const EibprSettings& frame) {
  // The automatic s and gamma, as a path renders (the bench's rows fix s).
  EibprSettings lod = frame;
  lod.bufferRatio = 0.0f;
  lod.gamma = 0.0f;
  EibprSettings all = lod;
  all.pointBudget = 0;
  all.lodPointsPerPixel = 0.0f;
  Popping p;
  p.model = model;
  p.frames = frames;
  const float aspect = static_cast<float>(lod.width) / static_cast<float>(lod.height);
  const WorldSphere sphere = renderer.boundingSphere();
  const EibprSettings* settings[2] = {&lod, &all};
  cv::Mat prevColor[2], prevDepth[2];
  Camera prevCamera;
  for (int k = 0; k < frames; ++k) {
    const Camera camera = dollyFrame(renderer, aspect, k, frames);
    // The warping reprojects through the projection, whose x and y do not
    // depend on the planes: the bounding sphere's do.
    const Camera warped = camera.withClipPlanesFor(sphere.centre, sphere.radius);
    double jump[2] = {0.0, 0.0}, error[2] = {0.0, 0.0};
    for (int i = 0; i < 2; ++i) {
      const Frame f = renderer.render(camera, *settings[i]);
      // Every point, on the LOD frame's buffer and gamma: only the points differ.
      if (i == 0) {
        std::cerr << kProgram << ":   frame " << k << ": s " << fixed(f.stats.bufferRatio, 2)
                  << ", gamma " << f.stats.gamma << ", " << f.stats.pointsSelected << " of "
                  << f.stats.pointsInView << " points in view\n";
        if (k > 0)
          p.largestStepOfS = std::max(
              p.largestStepOfS,
              std::abs(std::log(static_cast<double>(f.stats.bufferRatio) / all.bufferRatio)));
        all.bufferRatio = f.stats.bufferRatio;
        all.gamma = f.stats.gamma;
      }
      const cv::Mat depth = renderer.readAov(Aov::Depth).clone();
      if (k > 0) {
        const WarpingError e = warpingError(prevColor[i], prevDepth[i], prevCamera, f.color, depth,
                                            warped, 3.0f * f.stats.gamma);
        jump[i] = e.jumpFraction;
        error[i] = e.meanAbsDiff;
      }
      prevColor[i] = f.color.clone();
      prevDepth[i] = depth;
    }
    prevCamera = warped;
    if (k == 0) continue;
    const double share = std::max(0.0, jump[0] - jump[1]);
    p.jumpLod += jump[0] / (frames - 1);
    p.jumpAll += jump[1] / (frames - 1);
    p.errorLod += error[0] / (frames - 1);
    p.errorAll += error[1] / (frames - 1);
    p.share += share / (frames - 1);
    p.maxShare = std::max(p.maxShare, share);
  }
  return p;
}

std::vector<std::string> poppingInputs(const PoppingArgs& popping, const Args& args) {
  if (!popping.inputs.empty()) return popping.inputs;
  std::vector<std::string> inputs{"builtin:dense:1M"};
  const std::filesystem::path conf = std::filesystem::path(args.dataDir) / "bunny_scans/bun.conf";
  std::error_code ec;
  if (!args.noData && !args.dataDir.empty() && std::filesystem::is_regular_file(conf, ec))
    inputs.push_back(conf.lexically_normal().string());
  return inputs;
}

}  // namespace

void addPoppingOptions(CLI::App& program, PoppingArgs& popping) {
  app::addOption(program, "--popping-frames", popping.frames,
                 "Dolly frames of the level of detail's popping measure, pass one at the "
                 "default level of detail against every point (0: skip)")
      ->check(CLI::Range(0, 3600))
      ->check(CLI::Validator(
          [](const std::string& v) {
            return v == "1" ? std::string(
                                  "the measure compares consecutive frames: give 2 or "
                                  "more, or 0 to skip it")
                            : std::string();
          },
          "0 or 2 and more"));
  program.add_option("--popping-input", popping.inputs,
                     "Models of the popping measure (default: builtin:dense:1M and the bunny)");
}

std::vector<Popping> measurePopping(const PoppingArgs& popping, const Args& args) {
  std::vector<Popping> rows;
  if (popping.frames < 2) return rows;
  ContextOptions options;
  options.backend = app::chosenBackend(args.frame.backend);
  auto context = createContext(options);
  Renderer renderer(*context);
  for (const std::string& input : poppingInputs(popping, args)) {
    std::cerr << kProgram << ": " << input << ": popping over a " << popping.frames
              << "-frame dolly\n";
    renderer.setPointCloud(loadInputs({input}));
    rows.push_back(measureDolly(renderer, input, popping.frames, args.frame.eibpr));
  }
  return rows;
}

nlohmann::json poppingJson(const std::vector<Popping>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const Popping& p : rows) {
    j.push_back({{"model", p.model},
                 {"frames", p.frames},
                 {"jump_fraction_lod", p.jumpLod},
                 {"jump_fraction_every_point", p.jumpAll},
                 {"popping_share", p.share},
                 {"popping_share_max", p.maxShare},
                 {"warping_error_lod", p.errorLod},
                 {"warping_error_every_point", p.errorAll},
                 {"largest_step_of_s", std::exp(p.largestStepOfS) - 1.0}});
  }
  return j;
}

void printPopping(const std::vector<Popping>& rows, std::ostream& out) {
  for (const Popping& p : rows) {
    out << p.model << ": popping over a " << p.frames << "-frame dolly (pass one): share "
        << fixed(100.0 * p.share, 3) << "% (largest " << fixed(100.0 * p.maxShare, 3)
        << "%), jumps " << fixed(100.0 * p.jumpLod, 3) << "% at the default level of detail, "
        << fixed(100.0 * p.jumpAll, 3) << "% with every point; warping error "
        << fixed(p.errorLod, 2) << " and " << fixed(p.errorAll, 2) << "; s moves by at most "
        << fixed(100.0 * (std::exp(p.largestStepOfS) - 1.0), 1) << "% a frame\n";
  }
}

}  // namespace pbpr::bench
