#include <pbpr/denoise.h>
#include <pbpr/error.h>

#include <cmath>
#include <sstream>

namespace pbpr {

DenoiseOptions DenoiseOptions::parse(std::string_view spec) {
  DenoiseOptions o;
  if (spec.empty() || spec == "none") return o;
  if (spec == "light") {
    o.statisticalOutliers = true;
    return o;
  }
  if (spec == "strong") {
    o.statisticalOutliers = o.radiusOutliers = o.movingLeastSquares = true;
    return o;
  }
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = spec.find(',', start);
    const std::string_view step = spec.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (step == "sor") {
      o.statisticalOutliers = true;
    } else if (step == "ror") {
      o.radiusOutliers = true;
    } else if (step == "voxel") {
      o.voxelGrid = true;
    } else if (step == "mls") {
      o.movingLeastSquares = true;
    } else {
      throw UsageError(
          "unknown denoising step '" + std::string(step) +
          "': use none, light (sor), strong (sor,ror,mls) or a comma list of sor, ror, voxel, mls");
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return o;
}

void DenoiseOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (sorNeighbors < 1 || sorNeighbors > 1000)
    throw UsageError("sor neighbours must be in 1..1000");
  if (!positive(sorStddevs) || sorStddevs > 100.0)
    throw UsageError("sor stddev multiplier must be in (0, 100]");
  if (!positive(rorRadius) || rorRadius > 1000.0)
    throw UsageError("ror radius must be in (0, 1000] sampling intervals");
  if (rorMinNeighbors < 1 || rorMinNeighbors > 10000)
    throw UsageError("ror minimum neighbours must be in 1..10000");
  if (!positive(voxelSize) || voxelSize > 1e6)
    throw UsageError("voxel size must be in (0, 1e6] sampling intervals");
  if (!positive(mlsRadius) || mlsRadius > 1000.0)
    throw UsageError("mls radius must be in (0, 1000] sampling intervals");
  if (mlsOrder < 0 || mlsOrder > 5) throw UsageError("mls polynomial order must be in 0..5");
}

std::string DenoiseOptions::describe() const {
  std::string s;
  auto add = [&](bool on, const char* name) {
    if (on) s += (s.empty() ? "" : ",") + std::string(name);
  };
  add(statisticalOutliers, "sor");
  add(radiusOutliers, "ror");
  add(voxelGrid, "voxel");
  add(movingLeastSquares, "mls");
  return s.empty() ? "none" : s;
}

}  // namespace pbpr
