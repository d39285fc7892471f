// pbpr-microbench: Google Benchmark timings of library functions that need
// no GL context: the built-in scanner, the sampling-interval estimate (exact
// and sampled), bounds, preparing a large cloud (the level of detail),
// reading a text point file and a LAS file, colour by attribute and the
// painterly post-process.
//
//   build/bench/pbpr-microbench [--benchmark_filter=REGEX] [--benchmark_format=json]

#include <pbpr/builtin.h>
#include <pbpr/coloring.h>
#include <pbpr/denoise.h>
#include <pbpr/io.h>
#include <pbpr/painterly.h>
#include <pbpr/point_cloud.h>
#include <pbpr/post.h>
#include <pbpr/renderer.h>

#include <benchmark/benchmark.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

#include "las_writer.h"

namespace {

// builtin:scene, made once and shared by the benchmarks that only read it.
const pbpr::PointCloud& scene() {
  static const pbpr::PointCloud cloud = pbpr::makeScannedScene();
  return cloud;
}

void BM_MakeScannedScene(benchmark::State& state) {
  pbpr::ScannedSceneOptions options;
  options.views = static_cast<int>(state.range(0));
  std::size_t points = 0;
  for (auto _ : state) {
    pbpr::PointCloud cloud = pbpr::makeScannedScene(options);
    points = cloud.size();
    benchmark::DoNotOptimize(cloud.positions.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(points));
}
BENCHMARK(BM_MakeScannedScene)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond);

void BM_MakeSphere(benchmark::State& state) {
  const auto count = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    pbpr::PointCloud cloud = pbpr::makeSphere(count);
    benchmark::DoNotOptimize(cloud.positions.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_MakeSphere)->Arg(40000)->Arg(400000)->Unit(benchmark::kMillisecond);

// The kd-tree per scan plus the median nearest-neighbour query; the argument
// is maxQueries per scan (the library's default is 20000).
void BM_ComputeSamplingInterval(benchmark::State& state) {
  pbpr::PointCloud cloud = scene();  // a copy: the call writes ScanInfo fields
  const auto maxQueries = static_cast<std::size_t>(state.range(0));
  double h = 0.0;
  for (auto _ : state) {
    h = pbpr::computeSamplingInterval(cloud, maxQueries);
    benchmark::DoNotOptimize(h);
  }
  state.counters["interval"] = h;
  state.counters["points"] = static_cast<double>(cloud.size());
}
BENCHMARK(BM_ComputeSamplingInterval)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

void BM_Bounds(benchmark::State& state) {
  const pbpr::PointCloud& cloud = scene();
  for (auto _ : state) {
    pbpr::Bounds b = cloud.bounds();
    benchmark::DoNotOptimize(b);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cloud.size()));
}
BENCHMARK(BM_Bounds)->Unit(benchmark::kMicrosecond);

void BM_BoundingSphere(benchmark::State& state) {
  const pbpr::PointCloud& cloud = scene();
  for (auto _ : state) {
    pbpr::BoundingSphere s = cloud.boundingSphere();
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(cloud.size()));
}
BENCHMARK(BM_BoundingSphere)->Unit(benchmark::kMicrosecond);

// A folder of its own under the system temp dir, removed at exit.
class TempDir {
 public:
  TempDir() {
    const auto base = std::filesystem::temp_directory_path();
    for (int i = 0; i < 1000; ++i) {
      const auto candidate =
          base / ("pbpr-microbench-" + std::to_string(::getpid()) + "-" + std::to_string(i));
      std::error_code ec;
      if (std::filesystem::create_directory(candidate, ec)) {
        path_ = candidate;
        return;
      }
    }
    throw std::runtime_error("pbpr-microbench: cannot create a folder under " + base.string());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// What setPointCloud does on the CPU for a large cloud: the level of
// detail's binning, shuffle and chunk densities (builtin:dense carries its
// sampling interval, so none is measured here).
void BM_PrepareCloud(benchmark::State& state) {
  pbpr::DenseSurfaceOptions options;
  options.points = static_cast<std::size_t>(state.range(0));
  const pbpr::PointCloud source = pbpr::makeDenseSurface(options);
  for (auto _ : state) {
    state.PauseTiming();
    pbpr::PointCloud copy = source;
    state.ResumeTiming();
    pbpr::PreparedCloud prepared(std::move(copy));
    benchmark::DoNotOptimize(prepared.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_PrepareCloud)->Arg(1000000)->Arg(5000000)->Unit(benchmark::kMillisecond);

// The sampling interval of one large scan: from 16 windows (above a
// million points) rather than a kd-tree over every point.
void BM_SampledSamplingInterval(benchmark::State& state) {
  pbpr::DenseSurfaceOptions options;
  options.points = static_cast<std::size_t>(state.range(0));
  pbpr::PointCloud cloud = pbpr::makeDenseSurface(options);
  double h = 0.0;
  for (auto _ : state) {
    h = pbpr::computeSamplingInterval(cloud);
    benchmark::DoNotOptimize(h);
  }
  state.counters["interval"] = h;
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SampledSamplingInterval)->Arg(5000000)->Unit(benchmark::kMillisecond);

// "x y z r g b" lines for a sphere of `count` points, written once per size.
std::string textFile(std::size_t count) {
  static TempDir dir;
  const auto path = dir.path() / ("sphere-" + std::to_string(count) + ".xyz");
  if (!std::filesystem::exists(path)) {
    const pbpr::PointCloud cloud = pbpr::makeSphere(count);
    std::ofstream out(path);
    char line[128];
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const glm::vec3& p = cloud.positions[i];
      const glm::u8vec3 c = cloud.hasColor() ? cloud.colors[i] : glm::u8vec3(200);
      std::snprintf(line, sizeof line, "%.6f %.6f %.6f %d %d %d\n", p.x, p.y, p.z, c.r, c.g, c.b);
      out << line;
    }
    if (!out) throw std::runtime_error("pbpr-microbench: cannot write " + path.string());
  }
  return path.string();
}

// Loading `path` of state.range(0) points, the reading only (the sampling
// interval off); the file stays in the page cache, so this is the decoding
// and the arrays, not the disk.
void benchmarkLoad(benchmark::State& state, const std::string& path) {
  pbpr::LoadOptions options;
  options.computeSamplingInterval = false;
  for (auto _ : state) {
    pbpr::PointCloud cloud = pbpr::loadInputs({path}, options);
    benchmark::DoNotOptimize(cloud.positions.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() *
                          static_cast<int64_t>(std::filesystem::file_size(path)));
}

void BM_LoadTextXyz(benchmark::State& state) {
  benchmarkLoad(state, textFile(static_cast<std::size_t>(state.range(0))));
}
BENCHMARK(BM_LoadTextXyz)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// A LAS file (point format 3: 34 bytes a point) of `count` points on a
// plane in UTM coordinates, written once per size by the tests' writer.
std::string lasFile(std::size_t count) {
  static TempDir dir;
  const auto path = dir.path() / ("plane-" + std::to_string(count) + ".las");
  if (!std::filesystem::exists(path)) {
    pbpr::test::LasSpec spec;
    spec.offset = glm::dvec3(500000.0, 5400000.0, 0.0);
    pbpr::test::writeLas(path.string(), spec, count, [&](std::uint64_t i) {
      pbpr::test::LasPoint p;
      p.xyz = spec.offset + glm::dvec3(0.01 * static_cast<double>(i % 1000),
                                       0.01 * static_cast<double>(i / 1000), 50.0);
      p.intensity = static_cast<std::uint16_t>(i);
      p.gpsTime = static_cast<double>(i);
      p.rgb = glm::u16vec3(static_cast<std::uint16_t>(i), 30000, 60000);
      return p;
    });
  }
  return path.string();
}

void BM_LoadLas(benchmark::State& state) {
  benchmarkLoad(state, lasFile(static_cast<std::size_t>(state.range(0))));
}
BENCHMARK(BM_LoadLas)->Arg(100000)->Arg(2000000)->Unit(benchmark::kMillisecond);

// attributeColors() in intensity mode (turbo, the 2nd and 98th
// percentiles, of a subsample above two million points) on intensities
// of a scattered order; the argument is the point count.
void BM_AttributeColors(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  pbpr::PointCloud cloud;
  cloud.name = "intensities";
  cloud.positions.assign(n, glm::vec3(0.0f));
  cloud.intensities.resize(n);
  std::uint32_t x = 1;
  for (float& v : cloud.intensities) {
    x = x * 1664525u + 1013904223u;
    v = static_cast<float>(x >> 16);
  }
  pbpr::ColorSettings settings;
  settings.mode = pbpr::ColorMode::Intensity;
  for (auto _ : state) {
    const std::vector<glm::u8vec3> colors = pbpr::attributeColors(cloud, settings);
    benchmark::DoNotOptimize(colors.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_AttributeColors)->Arg(2000000)->Arg(20000000)->Unit(benchmark::kMillisecond);

// A painted frame side x side and its AOVs as the post-process takes them:
// a sphere (depth and normals of its surface) filling about half the
// image's height, a box in front of its lower half (a depth edge and a
// crease), one pixel in 97 of the sphere a back-surface outlier, and a
// colour gradient.
struct PostFrame {
  cv::Mat color, depth, normal;
};

PostFrame postFrame(int side) {
  PostFrame f{cv::Mat(side, side, CV_8UC3), cv::Mat(side, side, CV_32F, cv::Scalar(0.0f)),
              cv::Mat(side, side, CV_32FC3, cv::Scalar(0.0f, 0.0f, 0.0f))};
  const float radius = 0.25f * static_cast<float>(side), centre = 0.5f * static_cast<float>(side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      f.color.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(x * 255 / side),
                                              static_cast<std::uint8_t>(y * 255 / side), 128);
      const float u = (static_cast<float>(x) - centre) / radius;
      const float v = (static_cast<float>(y) - centre) / radius;
      const bool box = u > -0.6f && u < 0.6f && v > 0.3f && v < 1.2f;
      if (box) {
        f.depth.at<float>(y, x) = 1.5f;
        f.normal.at<cv::Vec3f>(y, x) =
            u < 0.0f ? cv::Vec3f(-0.6f, 0.0f, 0.8f) : cv::Vec3f(0.6f, 0.0f, 0.8f);
      } else if (u * u + v * v < 1.0f) {
        const float w = std::sqrt(1.0f - u * u - v * v);
        const bool outlier = (y * side + x) % 97 == 0;
        f.depth.at<float>(y, x) = outlier ? 3.0f + w : 3.0f - w;
        f.normal.at<cv::Vec3f>(y, x) = outlier ? cv::Vec3f(-u, -v, w) : cv::Vec3f(u, -v, w);
      }
    }
  }
  return f;
}

// pbpr::postProcess of postFrame(side) with the default style's post
// (edge darkening's outlier filter, coverage and edges; saturation; the
// grain in screen space, cached after the first frame) at s = 2.72, as
// pbpr-bench's painterly rows run it.
void BM_PostProcess(benchmark::State& state) {
  const PostFrame f = postFrame(static_cast<int>(state.range(0)));
  pbpr::PostSettings post = pbpr::PainterlySettings{}.post;
  post.grainSpace = pbpr::GrainSpace::Screen;
  for (auto _ : state) {
    cv::Mat out = pbpr::postProcess(f.color, f.depth, f.normal, post, 7, nullptr, 2.72f);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(0));
}
BENCHMARK(BM_PostProcess)->Arg(512)->Arg(768)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
