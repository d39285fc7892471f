#include "passes/seen_points.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace pbpr {

namespace {

// The screen is measured in at most kCells x kCells cells of at least
// kCellPixels a side: coarse enough that a cell holds many samples (and
// many pixels), fine enough to tell a wall from the room's far end.
constexpr int kCells = 16;
constexpr int kCellPixels = 16;
// The share of the screen's covered cells sparser than the one the spacing
// is taken from. By area, not by points: the near walls of a corridor
// cover most of the screen with few points, its far end little with many;
// the sparse parts decide, so they get no holes.
constexpr double kSparseShare = 0.25;

// The value below which `share` of the weight lies; `values` is sorted
// by its first member.
template <typename T>
T weightedPercentile(std::vector<std::pair<T, double>>& values, double share) {
  std::sort(values.begin(), values.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  double total = 0.0;
  for (const auto& v : values) total += v.second;
  double below = 0.0;
  for (const auto& v : values) {
    below += v.second;
    if (below >= share * total) return v.first;
  }
  return values.back().first;
}

}  // namespace

bool eyeInsideSphere(const Camera& camera, const BoundingSphere& sphere) {
  const double dist = glm::length(camera.eye - glm::dvec3(sphere.centre));
  return dist < 1.01 * static_cast<double>(sphere.radius);
}

SeenPoints measureSeenPoints(const Camera& camera, int width, int height, const PointLod& lod,
                             const std::vector<glm::vec3>& positions) {
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const glm::mat4 vp = camera.projection(aspect) * camera.view();
  const int cellsOnSide = std::clamp(std::min(width, height) / kCellPixels, 1, kCells);
  std::vector<double> cells(static_cast<std::size_t>(cellsOnSide * cellsOnSide), 0.0);
  std::vector<std::pair<float, double>> depths;  // eye depth, points it stands for
  std::vector<const LodChunk*> chunks;
  double inChunks = 0.0, inView = 0.0;
  for (const LodChunk& chunk : lod.chunks)
    if (chunk.count > 0 && !boxOutsideView(chunk.box, vp)) {
      chunks.push_back(&chunk);
      inChunks += chunk.count;
    }
  for (const LodChunk* chunkIn : chunks) {
    const LodChunk& chunk = *chunkIn;
    // Each chunk's share of kSeenSamples, at least kSeenSamplesPerChunk.
    const auto share = static_cast<std::uint32_t>(std::ceil(kSeenSamples * chunk.count / inChunks));
    const std::uint32_t n = std::min(chunk.count, std::max(share, kSeenSamplesPerChunk));
    const double weight = static_cast<double>(chunk.count) / n;
    for (std::uint32_t i = chunk.first; i < chunk.first + n && i < positions.size(); ++i) {
      const glm::vec4 clip = vp * glm::vec4(positions[i], 1.0f);
      // In a perspective projection w is the eye depth.
      if (!(clip.w > camera.nearPlane && clip.w < camera.farPlane)) continue;
      const glm::vec2 ndc = glm::vec2(clip) / clip.w;
      if (std::abs(ndc.x) > 1.0f || std::abs(ndc.y) > 1.0f) continue;
      const auto cell = [&](float v) {
        return std::min(static_cast<int>((v + 1.0f) * 0.5f * cellsOnSide), cellsOnSide - 1);
      };
      cells[static_cast<std::size_t>(cell(ndc.y) * cellsOnSide + cell(ndc.x))] += weight;
      depths.emplace_back(clip.w, weight);
      inView += weight;
    }
  }
  SeenPoints seen;
  if (depths.empty()) return seen;
  seen.measured = true;
  seen.shareInView = std::min(1.0, inView / inChunks);
  seen.depth = weightedPercentile(depths, 0.5);
  // Points per screen pixel in each cell that has any.
  const double cellPixels = static_cast<double>(width) * height / static_cast<double>(cells.size());
  std::vector<std::pair<double, double>> density;
  for (double c : cells)
    if (c > 0.0) density.emplace_back(c / cellPixels, 1.0);
  const double perPixel = weightedPercentile(density, kSparseShare);
  const double tanHalf = std::tan(glm::radians(static_cast<double>(camera.fovYDegrees)) * 0.5);
  const double screenPixel = 2.0 * seen.depth * tanHalf / height;
  seen.spacing = screenPixel / std::sqrt(perPixel);
  return seen;
}

SeenPoints planningView(const Camera& camera, int width, int height, const BoundingSphere& sphere,
                        double samplingInterval, const PointLod& lod,
                        const std::vector<glm::vec3>& positions) {
  // The blend runs from 0.9 radii (all seen) to the surface (all sphere).
  constexpr double kBlendWidth = 0.1;
  const auto toCentre = static_cast<double>(glm::length(glm::vec3(camera.eye) - sphere.centre));
  const double w =
      std::clamp((1.0 - toCentre / static_cast<double>(sphere.radius)) / kBlendWidth, 0.0, 1.0);
  if (!(w > 0.0)) return {};
  SeenPoints seen = measureSeenPoints(camera, width, height, lod, positions);
  if (!seen.measured || w >= 1.0) return seen;
  const auto mix = [w](double sphereValue, double seenValue) {
    return std::exp((1.0 - w) * std::log(std::max(sphereValue, 1e-30)) +
                    w * std::log(std::max(seenValue, 1e-30)));
  };
  seen.depth = static_cast<float>(mix(toCentre, seen.depth));
  seen.spacing = mix(samplingInterval, seen.spacing);
  seen.shareInView = mix(1.0, seen.shareInView);
  return seen;
}

namespace {

// The least and the largest eye depth of `box`: depth along the view axis
// is linear, so its extremes over a box are at its corners.
std::pair<float, float> boxDepths(const Bounds& box, const glm::vec3& eye,
                                  const glm::vec3& forward) {
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  for (int k = 0; k < 8; ++k) {
    const glm::vec3 p((k & 1) ? box.max.x : box.min.x, (k & 2) ? box.max.y : box.min.y,
                      (k & 4) ? box.max.z : box.min.z);
    const float depth = glm::dot(p - eye, forward);
    lo = std::min(lo, depth);
    hi = std::max(hi, depth);
  }
  return {lo, hi};
}

// The least eye depth of the chunk's points in front of the eye and inside
// the view's sides (a point outside them is not drawn); `tanX`, `tanY`: the
// half field of view's tangents, with a margin.
float nearestInView(const LodChunk& chunk, const std::vector<glm::vec3>& positions,
                    const glm::mat4& view, float tanX, float tanY) {
  float nearest = std::numeric_limits<float>::max();
  const std::size_t end = std::min<std::size_t>(positions.size(), chunk.first + chunk.count);
  for (std::size_t i = chunk.first; i < end; ++i) {
    const glm::vec3 v(view * glm::vec4(positions[i], 1.0f));
    const float depth = -v.z;
    if (depth > 0.0f && std::abs(v.x) <= depth * tanX && std::abs(v.y) <= depth * tanY)
      nearest = std::min(nearest, depth);
  }
  return nearest;
}

}  // namespace

Camera clipPlanesForChunksInView(const Camera& camera, const BoundingSphere& sphere,
                                 const PointLod& lod, const std::vector<glm::vec3>& positions,
                                 float aspect) {
  if (!eyeInsideSphere(camera, sphere)) return camera;
  const glm::mat4 view = camera.view();
  const glm::mat4 vp = camera.projection(aspect) * view;
  const glm::vec3 eye(camera.eye);
  const glm::vec3 forward = glm::normalize(glm::vec3(camera.target - camera.eye));
  const float tanY = std::tan(glm::radians(camera.fovYDegrees) * 0.5f) * 1.05f;
  const float tanX = tanY * aspect;
  float nearest = std::numeric_limits<float>::max(), farthest = 0.0f;
  bool any = false;
  for (const LodChunk& chunk : lod.chunks) {
    if (chunk.count == 0 || boxOutsideView(chunk.box, vp)) continue;
    any = true;
    const auto [lo, hi] = boxDepths(chunk.box, eye, forward);
    farthest = std::max(farthest, hi);
    // A chunk around the eye's plane: its points in view decide.
    nearest = std::min(nearest, lo > 0.0f ? lo : nearestInView(chunk, positions, view, tanX, tanY));
  }
  if (!any || !(farthest > 0.0f)) return camera;
  Camera c = camera;
  // A margin as the sphere's planes have, so that the farthest points are
  // not on the plane.
  c.farPlane = std::min(camera.farPlane, farthest * 1.05f);
  // Half the nearest point's depth: the surface's fits (means of a pixel's
  // neighbourhood) and splats (discs) may come a little nearer than their
  // points. Never nearer than 1e-4 of the far plane (24-bit depth keeps its
  // precision), never beyond half of it.
  c.nearPlane = std::clamp(nearest * 0.5f, c.farPlane * 1e-4f, c.farPlane * 0.5f);
  return c;
}

}  // namespace pbpr
