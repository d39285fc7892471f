#include "splat_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>

namespace pbpr::splatgen {
namespace {

constexpr float kPi = 3.14159265358979f;

// Uniform and normal numbers from mt19937's exactly specified sequence (the
// standard library's distributions differ between implementations).
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  float uniform() { return static_cast<float>(engine_() >> 8) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  float normal() {
    const float u = std::max(uniform(), 1e-7f);
    return std::sqrt(-2.0f * std::log(u)) * std::cos(2.0f * kPi * uniform());
  }
  std::uint32_t below(std::uint32_t n) { return engine_() % n; }
  glm::vec3 direction() {
    const float z = uniform(-1.0f, 1.0f);
    const float a = uniform(0.0f, 2.0f * kPi);
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    return {r * std::cos(a), r * std::sin(a), z};
  }

 private:
  std::mt19937 engine_;
};

// A point of the scene's surfaces in its natural frame (y up, the ground at
// y = 0), with the surface's unit normal and colour.
struct SurfacePoint {
  glm::vec3 p, n, color;
};

const glm::vec3 kSphereCentre(-0.8f, 0.6f, 0.2f);
constexpr float kSphereRadius = 0.6f;
const glm::vec3 kRingCentre(0.9f, 0.65f, -0.3f);  // a ring standing in the x-y plane
constexpr float kRingRadius = 0.45f, kTubeRadius = 0.18f;
constexpr float kGroundRadius = 2.0f;

float groundArea() {
  return kPi * kGroundRadius * kGroundRadius;
}
float sphereArea() {
  return 4.0f * kPi * kSphereRadius * kSphereRadius;
}
float ringArea() {
  return 4.0f * kPi * kPi * kRingRadius * kTubeRadius;
}

SurfacePoint groundPoint(Random& random) {
  const float r = kGroundRadius * std::sqrt(random.uniform());
  const float a = random.uniform(0.0f, 2.0f * kPi);
  const glm::vec3 p(r * std::cos(a), 0.0f, r * std::sin(a));
  const bool light = (static_cast<int>(std::floor(p.x * 2.0f) + std::floor(p.z * 2.0f)) & 1) != 0;
  return {p, {0, 1, 0}, light ? glm::vec3(0.6f, 0.62f, 0.45f) : glm::vec3(0.3f, 0.36f, 0.24f)};
}

SurfacePoint spherePoint(Random& random) {
  const glm::vec3 n = random.direction();
  const glm::vec3 p = kSphereCentre + kSphereRadius * n;
  const float h = p.y / (2.0f * kSphereRadius);
  return {p, n, {0.85f, 0.2f + 0.6f * h, 0.12f}};
}

SurfacePoint ringPoint(Random& random) {
  // Uniform over the torus' area: the tube's angle weighted by its distance
  // from the axis.
  float v = 0.0f;
  do {
    v = random.uniform(0.0f, 2.0f * kPi);
  } while (random.uniform() * (kRingRadius + kTubeRadius) >
           kRingRadius + kTubeRadius * std::cos(v));
  const float u = random.uniform(0.0f, 2.0f * kPi);
  const glm::vec3 radial(std::cos(u), std::sin(u), 0.0f);
  const glm::vec3 n = std::cos(v) * radial + std::sin(v) * glm::vec3(0, 0, 1);
  const glm::vec3 p = kRingCentre + kRingRadius * radial + kTubeRadius * n;
  return {p, n, {0.15f, 0.3f + 0.2f * std::sin(3.0f * u), 0.8f}};
}

// The capture's frame from the natural one: turned half a turn about x (y
// down, z away from the camera) and set in front of the camera.
const glm::quat kToCapture = glm::angleAxis(kPi, glm::vec3(1, 0, 0));
const glm::vec3 kCaptureOffset(0.0f, 0.5f, 4.0f);

glm::vec3 toCapture(const glm::vec3& p) {
  return kToCapture * p + kCaptureOffset;
}

// A rotation whose columns are the axes `a`, `b`, `c` (orthonormal), in a
// shuffled order: column perm[k] holds axis k, one axis negated where that
// is needed to keep the matrix a rotation. Returns the axis scales in the
// same order.
glm::quat shuffledFrame(Random& random, const glm::vec3 axes[3], const float scales[3],
                        glm::vec3& columnScales) {
  int perm[3] = {0, 1, 2};
  for (int k = 2; k > 0; --k)
    std::swap(perm[k], perm[random.below(static_cast<std::uint32_t>(k + 1))]);
  glm::mat3 m;
  for (int k = 0; k < 3; ++k) {
    m[perm[k]] = axes[k];
    columnScales[perm[k]] = scales[k];
  }
  if (glm::determinant(m) < 0.0f) m[perm[0]] = -m[perm[0]];
  return glm::normalize(glm::quat_cast(m));
}

// The file's rotation: the unit quaternion times a length and a sign no
// reader may depend on.
glm::vec4 storedRotation(Random& random, const glm::quat& q) {
  const float k = random.uniform(0.3f, 3.0f) * (random.uniform() < 0.5f ? -1.0f : 1.0f);
  return {k * q.w, k * q.x, k * q.y, k * q.z};
}

float logit(float alpha) {
  return std::log(alpha / (1.0f - alpha));
}

void fillRest(Random& random, int degree, Gaussian& g) {
  const int n = 3 * ((degree + 1) * (degree + 1) - 1);
  g.fRest.resize(static_cast<std::size_t>(n));
  for (float& v : g.fRest) v = 0.05f * random.normal();
}

glm::vec3 fdcFor(const glm::vec3& color) {
  return (color - 0.5f) / static_cast<float>(kShC0);
}

Gaussian surfaceGaussian(Random& random, const SurfacePoint& s, float spacing, int degree) {
  Gaussian g;
  const glm::vec3 helper = std::abs(s.n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 t0 = glm::normalize(glm::cross(s.n, helper));
  const glm::vec3 t1 = glm::cross(s.n, t0);
  const float spin = random.uniform(0.0f, 2.0f * kPi);
  const glm::vec3 axes[3] = {std::cos(spin) * t0 + std::sin(spin) * t1,
                             -std::sin(spin) * t0 + std::cos(spin) * t1, s.n};
  const float scales[3] = {0.75f * spacing * random.uniform(0.9f, 1.5f),
                           0.75f * spacing * random.uniform(0.5f, 0.85f),
                           0.05f * spacing * random.uniform(0.5f, 1.5f)};
  glm::vec3 columnScales;
  const glm::quat q = kToCapture * shuffledFrame(random, axes, scales, columnScales);
  g.position = toCapture(s.p + 0.2f * scales[2] * random.normal() * s.n);
  g.logScale = glm::log(columnScales);
  g.rot = storedRotation(random, q);
  g.surfaceNormal = glm::normalize(kToCapture * s.n);
  const glm::vec3 noise(random.normal(), random.normal(), random.normal());
  g.fdc = fdcFor(s.color + 0.05f * noise);
  g.opacityLogit = logit(random.uniform(0.5f, 0.99f));
  fillRest(random, degree, g);
  return g;
}

SurfacePoint anySurfacePoint(Random& random) {
  const float total = groundArea() + sphereArea() + ringArea();
  const float pick = random.uniform(0.0f, total);
  if (pick < groundArea()) return groundPoint(random);
  if (pick < groundArea() + sphereArea()) return spherePoint(random);
  return ringPoint(random);
}

// A Gaussian of any rotation and the given scales.
void randomlyTurned(Random& random, const glm::vec3& scales, Gaussian& g) {
  glm::vec4 q(random.normal(), random.normal(), random.normal(), random.normal());
  q = glm::normalize(q);
  g.rot = storedRotation(random, glm::quat(q.x, q.y, q.z, q.w));
  g.logScale = glm::log(scales);
}

}  // namespace

glm::vec3 Gaussian::color() const {
  return glm::clamp(0.5f + static_cast<float>(kShC0) * fdc, 0.0f, 1.0f);
}
float Gaussian::opacity() const {
  return 1.0f / (1.0f + std::exp(-opacityLogit));
}
glm::vec3 Gaussian::scale() const {
  return glm::exp(logScale);
}
glm::quat Gaussian::rotation() const {
  const glm::vec4 u = glm::normalize(rot);
  return glm::quat(u.x, u.y, u.z, u.w);
}

Scene makeScene(const SceneOptions& options) {
  Random random(options.seed);
  Scene scene;
  scene.shDegree = std::clamp(options.shDegree, 0, 3);
  const float area = groundArea() + sphereArea() + ringArea();
  scene.spacing = std::sqrt(area / static_cast<float>(std::max(options.surfaceGaussians, 1)));
  scene.centre = toCapture(glm::vec3(0.0f, 0.6f, 0.0f));
  scene.radius = kGroundRadius + 0.1f;
  for (int i = 0; i < options.surfaceGaussians; ++i) {
    scene.gaussians.push_back(
        surfaceGaussian(random, anySurfacePoint(random), scene.spacing, scene.shDegree));
  }
  for (int i = 0; i < options.transparentGaussians; ++i) {
    const SurfacePoint s = anySurfacePoint(random);
    Gaussian g;
    g.kind = Kind::Transparent;
    g.position = toCapture(s.p + random.uniform(-3.0f, 3.0f) * scene.spacing * s.n);
    randomlyTurned(random,
                   scene.spacing * glm::vec3(random.uniform(0.5f, 1.5f), random.uniform(0.5f, 1.5f),
                                             random.uniform(0.2f, 1.0f)),
                   g);
    g.fdc = fdcFor(s.color);
    g.opacityLogit = logit(random.uniform(0.002f, 0.03f));
    fillRest(random, scene.shDegree, g);
    scene.gaussians.push_back(g);
  }
  for (int i = 0; i < options.floaters; ++i) {
    glm::vec3 d = random.direction();
    d.y = std::abs(d.y);  // above the ground (natural frame)
    Gaussian g;
    g.kind = Kind::Floater;
    g.position =
        toCapture(glm::vec3(0.0f, 0.6f, 0.0f) + random.uniform(3.0f, 5.0f) * scene.radius * d);
    const float size = random.uniform(0.3f, 0.7f) * scene.radius;
    randomlyTurned(random, glm::vec3(size, random.uniform(0.5f, 1.0f) * size, 0.02f * size), g);
    g.fdc = fdcFor(glm::vec3(random.uniform(0.7f, 0.95f)));
    g.opacityLogit = logit(random.uniform(0.3f, 0.7f));
    fillRest(random, scene.shDegree, g);
    scene.gaussians.push_back(g);
  }
  return scene;
}

namespace {

// A PLY property: its name and where its value sits in a Gaussian.
struct Property {
  std::string name;
  float (*value)(const Gaussian& g, int k);
  int k;
};

std::vector<Property> inriaProperties(int restCount, bool normals) {
  std::vector<Property> p;
  const char* xyz[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    p.push_back({xyz[k], [](const Gaussian& g, int i) { return g.position[i]; }, k});
  if (normals) {
    const char* n[3] = {"nx", "ny", "nz"};
    for (int k = 0; k < 3; ++k) p.push_back({n[k], [](const Gaussian&, int) { return 0.0f; }, k});
  }
  for (int k = 0; k < 3; ++k)
    p.push_back(
        {"f_dc_" + std::to_string(k), [](const Gaussian& g, int i) { return g.fdc[i]; }, k});
  for (int k = 0; k < restCount; ++k) {
    p.push_back({"f_rest_" + std::to_string(k),
                 [](const Gaussian& g, int i) { return g.fRest[static_cast<std::size_t>(i)]; }, k});
  }
  p.push_back({"opacity", [](const Gaussian& g, int) { return g.opacityLogit; }, 0});
  for (int k = 0; k < 3; ++k)
    p.push_back(
        {"scale_" + std::to_string(k), [](const Gaussian& g, int i) { return g.logScale[i]; }, k});
  for (int k = 0; k < 4; ++k)
    p.push_back({"rot_" + std::to_string(k), [](const Gaussian& g, int i) { return g.rot[i]; }, k});
  return p;
}

template <class It>
void shuffle(It begin, It end, Random& random) {
  for (auto n = end - begin; n > 1; --n)
    std::swap(begin[n - 1], begin[random.below(static_cast<std::uint32_t>(n))]);
}

}  // namespace

std::string write3dgsPly(const Scene& scene, const PlyOptions& options) {
  const int restCount = 3 * ((scene.shDegree + 1) * (scene.shDegree + 1) - 1);
  std::vector<Property> props = inriaProperties(restCount, options.zeroNormals);
  Random random(options.seed);
  if (options.shuffleRest) {
    auto first = std::find_if(props.begin(), props.end(),
                              [](const Property& p) { return p.name.rfind("f_rest_", 0) == 0; });
    shuffle(first, first + restCount, random);
  }
  if (options.shuffleAll) shuffle(props.begin(), props.end(), random);
  std::string out = "ply\nformat ";
  out += options.ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  out += "comment generated Gaussian splat scene (pbpr splat_scene)\n";
  out += "element vertex " + std::to_string(scene.gaussians.size()) + "\n";
  for (const Property& p : props) out += "property float " + p.name + "\n";
  out += "end_header\n";
  char text[32];
  for (const Gaussian& g : scene.gaussians) {
    for (std::size_t k = 0; k < props.size(); ++k) {
      const float v = props[k].value(g, props[k].k);
      if (options.ascii) {
        std::snprintf(text, sizeof text, "%.9g", static_cast<double>(v));
        out += text;
        out += k + 1 < props.size() ? ' ' : '\n';
      } else {
        char bytes[4];
        std::memcpy(bytes, &v, 4);  // little-endian hosts (x86, arm)
        out.append(bytes, 4);
      }
    }
  }
  return out;
}

std::vector<std::size_t> splatOrder(const Scene& scene) {
  std::vector<std::size_t> order(scene.gaussians.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto weight = [&](std::size_t i) {
    const Gaussian& g = scene.gaussians[i];
    return std::exp(static_cast<double>(g.logScale.x + g.logScale.y + g.logScale.z)) *
           static_cast<double>(g.opacity());
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return weight(a) > weight(b); });
  return order;
}

std::string writeSplat(const Scene& scene) {
  std::string out;
  out.reserve(scene.gaussians.size() * 32);
  const auto byte = [](double v) {
    return static_cast<char>(static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0)));
  };
  for (std::size_t i : splatOrder(scene)) {
    const Gaussian& g = scene.gaussians[i];
    const glm::vec3 s = g.scale();
    const float floats[6] = {g.position.x, g.position.y, g.position.z, s.x, s.y, s.z};
    char bytes[24];
    std::memcpy(bytes, floats, 24);
    out.append(bytes, 24);
    for (int k = 0; k < 3; ++k) out += byte((0.5 + kShC0 * static_cast<double>(g.fdc[k])) * 255.0);
    out += byte(static_cast<double>(g.opacity()) * 255.0);
    const glm::vec4 u = glm::normalize(g.rot);
    for (int k = 0; k < 4; ++k) out += byte(static_cast<double>(u[k]) * 128.0 + 128.0);
  }
  return out;
}

}  // namespace pbpr::splatgen
