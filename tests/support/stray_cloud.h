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

namespace pbpr::test {

/// The framing defects' objects (test_defects_framing.cpp): surfaces sampled
/// uniformly at random over their area, centred at 0.
enum class FramingShape {
  Sphere,  ///< radius 1
  Rod,     ///< a closed cylinder along x, 2.4 long, radius 0.2: wide
  Slab,    ///< a box 0.7 x 2 x 0.3 (x, y, z): tall and flat
};
const char* toString(FramingShape shape);

/// Where the strays lie: none, one cluster (radius 0.03 radii) to the left,
/// a little above and behind the object, or each on its own in a random
/// direction.
enum class StrayLayout { None, Cluster, Spread };
const char* toString(StrayLayout layout);

struct FramingCloudOptions {
  std::size_t objectPoints = 60000;
  int strays = 30;  ///< 0.05% of the default object
  /// The strays' distance from the object's bounding-sphere centre, in
  /// that sphere's radii (a spread stray up to 5% farther).
  float strayRadii = 2.0f;
  StrayLayout layout = StrayLayout::Cluster;
};

/// The shape and its strays, deterministic.
PointCloud shapeWithStrays(FramingShape shape, const FramingCloudOptions& options);

}  // namespace pbpr::test
