// pbpr-viewer's loads (app.h): loading and preparing off the render thread,
// a large cloud's first level shown while the rest is prepared.

#include "app.h"

#include <pbpr/error.h>
#include <pbpr/io.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <iostream>
#include <memory>
#include <utility>

namespace pbpr::viewer {
namespace {

// Clouds above this many points show a first level of about this size
// while the rest is prepared.
constexpr std::size_t kFirstLevelPoints = 1000000;

bool ready(const std::future<Loaded>& f) {
  return f.valid() && f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

void show(App& app, Renderer& renderer, Loaded loaded, bool firstLevel) {
  if (loaded.streamed)
    renderer.setStreamedCloud(loaded.streamed);
  else
    renderer.setPointCloud(std::move(loaded.cloud));
  renderer.setUpAxis(app.upAxis);
  app.streamed = loaded.streamed;
  app.hasCloud = true;
  ++app.sceneRevision;
  app.points = loaded.points;
  app.scans = loaded.scans;
  app.samplingInterval = renderer.samplingInterval();
  app.loadError.clear();
  if (!app.loader.showingFirstLevel) app.orbit = Orbit{};  // a refinement keeps the view
  app.loader.showingFirstLevel = firstLevel;
}

}  // namespace

void startLoad(App& app, const std::vector<std::string>& inputs) {
  if (app.loader.busy()) return;
  app.loader.inputs = inputs;
  app.loader.started = Clock::now();
  const std::string denoise = app.denoise;
  if (streamsInputs(inputs)) {
    StreamOptions options;
    options.waitForNodes = false;  // frames draw what is in
    options.memoryLimit = app.memoryLimit;
    app.loader.job = std::async(std::launch::async, [inputs, denoise, options] {
      if (DenoiseOptions::parse(denoise).any())
        throw Error(inputs.front() + ": a streamed COPC file is not denoised (denoise: none)");
      auto cloud = std::make_shared<StreamedCloud>(inputs.front(), options);
      const auto points = static_cast<std::size_t>(cloud->points());
      return Loaded{PreparedCloud(PointCloud{}), points, 1, std::move(cloud)};
    });
    return;
  }
  auto first = std::make_shared<std::promise<Loaded>>();
  app.loader.firstLevel = first->get_future();
  app.loader.showingFirstLevel = false;
  app.loader.job = std::async(std::launch::async, [inputs, denoise, first] {
    LoadOptions options;
    options.denoise = DenoiseOptions::parse(denoise);
    PointCloud cloud = loadInputs(inputs, options);
    const std::size_t points = cloud.size();
    const std::size_t scans = cloud.scanCount();
    if (points > 2 * kFirstLevelPoints) {
      // Every k-th point: an even subsample whose spacing is sqrt(k) times
      // the cloud's, on screen in a fraction of the time the whole takes.
      const std::size_t k = points / kFirstLevelPoints;
      PointCloud coarse;
      coarse.name = cloud.name;
      coarse.origin = cloud.origin;
      coarse.samplingInterval = cloud.samplingInterval * std::sqrt(static_cast<double>(k));
      // With what colour by attribute and file normals read, so that the
      // first level is drawn as the whole will be.
      coarse.scans = cloud.scans;
      const auto take = [](auto& to, const auto& from, std::size_t i) {
        if (!from.empty()) to.push_back(from[i]);
      };
      for (std::size_t i = 0; i < points; i += k) {
        coarse.positions.push_back(cloud.positions[i]);
        take(coarse.colors, cloud.colors, i);
        take(coarse.intensities, cloud.intensities, i);
        take(coarse.normals, cloud.normals, i);
        take(coarse.classifications, cloud.classifications, i);
        take(coarse.scanIds, cloud.scanIds, i);
      }
      try {
        first->set_value(Loaded{PreparedCloud(std::move(coarse)), points, scans, nullptr});
      } catch (...) {
        first->set_exception(std::current_exception());
      }
    }
    return Loaded{PreparedCloud(std::move(cloud)), points, scans, nullptr};
  });
}

bool takeFinishedLoads(App& app, Renderer& renderer) {
  if (app.loader.busy() && ready(app.loader.firstLevel)) {
    try {
      Loaded first = app.loader.firstLevel.get();
      const std::size_t shown = first.cloud.size();
      show(app, renderer, std::move(first), true);
      std::cerr << "pbpr-viewer: showing a first level of " << shown << " of " << app.points
                << " points while the rest is prepared\n";
    } catch (const std::exception&) {
      // The whole cloud's job reports the same failure.
    }
    app.loader.firstLevel = {};
  }
  bool ok = true;
  if (app.loader.busy() && ready(app.loader.job)) {
    try {
      show(app, renderer, app.loader.job.get(), false);
    } catch (const std::exception& e) {
      app.loadError = e.what();
      app.loader.showingFirstLevel = false;
      ok = false;
    }
    app.loader.job = {};
    app.loader.firstLevel = {};
  }
  return ok;
}

std::string streamingStatus(const App& app) {
  if (!app.streamed) return {};
  const StreamedCloud::Status s = app.streamed->status();
  const std::string nodes = std::to_string(s.resident) + " of " + std::to_string(s.wanted);
  const std::string memory = " (" + std::to_string((s.bytes + (1u << 19)) >> 20) + " of " +
                             std::to_string(s.memoryLimit >> 20) + " MiB)";
  if (s.resident < s.wanted) return "streaming " + nodes + " nodes" + memory;
  return nodes + " nodes in memory" + memory;
}

}  // namespace pbpr::viewer
