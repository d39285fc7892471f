#pragma once
// The framing tests' cloud: a dense object (the built-in sphere, radius 1 at
// the origin) and a few dozen stray points in two small clusters far to one
// side, as a scan with outliers (like the Dragon's two stray clusters).

#include <pbpr/point_cloud.h>

#include <cstddef>

namespace pbpr::test {

struct StrayCloudOptions {
  std::size_t objectPoints = 100000;
  int strayPerCluster = 24;    ///< two clusters: 48 strays in all
  float strayDistance = 5.0f;  ///< clusters' centres from the object's, in object radii
  float straySpread = 0.04f;   ///< each cluster's radius
};

/// The object alone (strays = false) or with the strays, deterministic.
PointCloud sphereWithStrays(const StrayCloudOptions& options = {}, bool strays = true);

}  // namespace pbpr::test
