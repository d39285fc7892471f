#pragma once
// A generated 3D Gaussian splat capture of known content, for tests,
// benches and fuzz seeds: a scanned scene (a ground disc, a sphere resting
// on it and a ring standing beside it) turned into Gaussians along the
// surfaces, thin across them, with colours, opacities and rotations; some
// nearly transparent Gaussians near the surfaces and some large flat
// "floaters" far from the rest, as optimised captures have. The scene is in
// a capture's frame (x right, y down, z forward, the camera at 0 looking
// down +z). Written as an INRIA 3DGS PLY (its f_rest_* properties in a
// shuffled order, as some writers order them) or as a .splat. No library
// code: bytes from the scene's own numbers.

#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

namespace pbpr::splatgen {

/// The degree-0 spherical harmonic: colour = 0.5 + kShC0 * f_dc.
constexpr double kShC0 = 0.28209479177387814;

enum class Kind : std::uint8_t {
  Surface,      ///< on a surface, flat along it
  Transparent,  ///< near a surface, opacity below 0.03
  Floater,      ///< large, flat, far from the rest
};

/// One Gaussian as the PLY stores it.
struct Gaussian {
  Kind kind = Kind::Surface;
  glm::vec3 position{0.0f};
  glm::vec3 fdc{0.0f};            ///< f_dc_0..2
  std::vector<float> fRest;       ///< f_rest_0.. (3 * ((degree + 1)^2 - 1) of them)
  float opacityLogit = 0.0f;      ///< opacity: sigmoid of it is the alpha
  glm::vec3 logScale{0.0f};       ///< scale_0..2: natural logarithms of the standard deviations
  glm::vec4 rot{1, 0, 0, 0};      ///< rot_0..3: w x y z, not of unit length (as files hold them)
  glm::vec3 surfaceNormal{0.0f};  ///< unit, the surface's (Surface kind); 0 for the others

  /// The colour the degree-0 formula gives, clamped to [0, 1].
  glm::vec3 color() const;
  float opacity() const;       ///< sigmoid(opacityLogit)
  glm::vec3 scale() const;     ///< exp(logScale)
  glm::quat rotation() const;  ///< rot normalised
};

struct SceneOptions {
  int surfaceGaussians = 4000;
  int transparentGaussians = 200;
  int floaters = 12;
  int shDegree = 3;  ///< 0 to 3: f_rest count 0, 9, 24 or 45
  std::uint32_t seed = 1;
};

struct Scene {
  std::vector<Gaussian> gaussians;
  int shDegree = 3;
  glm::vec3 up{0.0f, -1.0f, 0.0f};  ///< the scene's up, in the capture frame
  glm::vec3 centre{0.0f};           ///< the middle of the surfaces
  float radius = 0.0f;              ///< the surfaces' extent around the centre
  float spacing = 0.0f;             ///< typical distance between neighbouring surface Gaussians
};

Scene makeScene(const SceneOptions& options = {});

struct PlyOptions {
  bool ascii = false;
  bool shuffleRest = true;  ///< f_rest_* in a shuffled order (else 0, 1, 2, ...)
  bool shuffleAll = false;  ///< every property in a shuffled order
  bool zeroNormals = true;  ///< nx ny nz of 0, as the INRIA code writes them
  std::uint32_t seed = 7;   ///< of the shuffles
};

/// The scene as a 3DGS PLY (binary little endian unless `ascii`).
std::string write3dgsPly(const Scene& scene, const PlyOptions& options = {});

/// The scene as a .splat: 32-byte records (x y z and the three scales as
/// float32, R G B A and w x y z as bytes), largest first, as the web
/// viewers' converter writes them.
std::string writeSplat(const Scene& scene);

/// The order of writeSplat's records: record k holds scene.gaussians[order[k]].
std::vector<std::size_t> splatOrder(const Scene& scene);

}  // namespace pbpr::splatgen
