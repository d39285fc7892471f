// Brushes: the built-in alpha patterns (the paper's Figure 7 shows three
// brush images; these are the project's own) and user brushes from PNG files.
//
// Every built-in brush is drawn from smooth functions of normalised
// coordinates u (along the stroke, x, -1..1) and v (across it, y, -1..1) on
// a supersampled canvas and box-filtered down to the requested size, so it is
// anti-aliased and looks the same at every size. All randomness comes from a
// SplitMix64 generator with a fixed seed per brush: a brush is the same on
// every platform and standard library (std:: distributions are not).
// Borders are zero so that a clamped texture lookup shows no edge.
#include <pbpr/brush.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "painterly/noise.h"
#include "random.h"

namespace pbpr {

namespace {

constexpr int kMinBrushSize = 8;
constexpr int kMaxBrushSize = 1024;
constexpr float kPi = 3.14159265358979f;

using detail::SplitMix64;

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

/// Smooth value noise (noise.h) from a generator of its own, seeded `seed`.
cv::Mat smoothNoise(cv::Size size, int cols, int rows, std::uint64_t seed) {
  SplitMix64 rng(seed);
  return detail::smoothNoise(size, cols, rows, rng);
}

/// Smooth 1D value noise over t in 0..1 (Catmull-Rom through random knots),
/// optionally periodic; about 0..1.
class Noise1D {
 public:
  Noise1D(int knots, bool periodic, SplitMix64& rng) : periodic_(periodic), knots_(knots) {
    for (float& k : knots_) k = rng.uniform();
  }
  float operator()(float t) const {
    const int n = static_cast<int>(knots_.size());
    const float x = t * static_cast<float>(periodic_ ? n : n - 1);
    const int i = static_cast<int>(std::floor(x));
    const float f = x - static_cast<float>(i);
    const float p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
    const float v =
        p1 + 0.5f * f *
                 (p2 - p0 +
                  f * (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3 + f * (3.0f * (p1 - p2) + p3 - p0)));
    return v;
  }

 private:
  float at(int i) const {
    const int n = static_cast<int>(knots_.size());
    if (periodic_) return knots_[static_cast<std::size_t>(((i % n) + n) % n)];
    return knots_[static_cast<std::size_t>(std::clamp(i, 0, n - 1))];
  }
  bool periodic_;
  std::vector<float> knots_;
};

/// Side of the supersampled canvas a brush is drawn on: at least 256 pixels
/// and twice the final size up to 512, then box-filtered down by an integer
/// factor (cv::INTER_AREA), which is the anti-aliasing.
int supersampleFactor(int size) {
  if (size >= 512) return 1;
  return std::max(2, (256 + size - 1) / size);
}

/// Normalised coordinate of pixel i's centre on a canvas of n pixels: -1..1.
float coord(int i, int n) {
  return (static_cast<float>(i) + 0.5f) / static_cast<float>(n) * 2.0f - 1.0f;
}

/// Box-filters the float pattern down to `size`, scales it so that its peak
/// is 255 and clears the border rows and columns.
cv::Mat finish(const cv::Mat& canvas, int size) {
  cv::Mat small;
  cv::resize(canvas, small, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  double maxVal = 0.0;
  cv::minMaxLoc(small, nullptr, &maxVal);
  cv::Mat out;
  small.convertTo(out, CV_8U, maxVal > 0.0 ? 255.0 / maxVal : 0.0);
  out.row(0).setTo(0);
  out.row(size - 1).setTo(0);
  out.col(0).setTo(0);
  out.col(size - 1).setTo(0);
  return out;
}

/// A soft round dab: a plateau in the middle, a smooth falloff to 0 at a
/// slightly irregular rim, and a faint mottling of the paint.
cv::Mat roundBrush(int size) {
  const int n = size * supersampleFactor(size);
  SplitMix64 rng(0x526F756E64ull);  // "Round"
  const Noise1D rim(14, true, rng);
  const cv::Mat mottle = smoothNoise({n, n}, 7, 7, rng.next());
  cv::Mat canvas(n, n, CV_32F);
  for (int y = 0; y < n; ++y) {
    const float v = coord(y, n);
    float* row = canvas.ptr<float>(y);
    const float* m = mottle.ptr<float>(y);
    for (int x = 0; x < n; ++x) {
      const float u = coord(x, n);
      const float angle = std::atan2(v, u) / (2.0f * kPi) + 0.5f;
      const float radius = 0.84f * (1.0f + 0.1f * (rim(angle) - 0.5f));
      const float t = std::sqrt(u * u + v * v) / radius;
      const float falloff = 1.0f - smoothstep(0.35f, 1.0f, t);
      row[x] = falloff * (0.9f + 0.1f * m[x]);
    }
  }
  return finish(canvas, size);
}

/// What distinguishes the two bristle brushes.
struct BristleStyle {
  std::uint64_t seed;
  int bristles;       ///< streaks across the width
  float halfWidth;    ///< of the body, in v
  float body;         ///< paint between the bristles, 0..1
  float minStrength;  ///< of a bristle (the strongest is 1)
  float raggedTail;   ///< how much shorter than the body a bristle may end, in u
  bool dry;           ///< broken streaks, holes, lighter at the tail
};

constexpr float kBristleHalfLength = 0.9f;  // of a bristle brush, in its [-1, 1] square

/// One streak of a bristle brush: its place across the width (v), its
/// Gaussian width, its strength and where it starts and ends along x.
struct Bristle {
  float v, sigma, strength, head, tail;
};

/// The bristles of `style`, drawn from `rng`, and for the dry brush each
/// one's breaks along the stroke (drawn in the same order).
std::vector<Bristle> drawBristles(const BristleStyle& style, SplitMix64& rng,
                                  std::vector<Noise1D>& breaks) {
  const float h = style.halfWidth;
  std::vector<Bristle> bristles(static_cast<std::size_t>(style.bristles));
  for (int i = 0; i < style.bristles; ++i) {
    Bristle& b = bristles[static_cast<std::size_t>(i)];
    // Jittered even spacing across the width: dense, irregular streaks.
    const float slot =
        (static_cast<float>(i) + rng.uniform(0.1f, 0.9f)) / static_cast<float>(style.bristles);
    b.v = -h + 2.0f * h * slot;
    b.sigma = rng.uniform(0.005f, 0.012f);
    b.strength = rng.uniform(style.minStrength, 1.0f);
    b.head = -kBristleHalfLength + rng.uniform(0.0f, 0.06f);
    b.tail = kBristleHalfLength - rng.uniform(0.0f, style.raggedTail);
    if (style.dry) breaks.emplace_back(14, false, rng);
  }
  return bristles;
}

/// Per bristle and column of an n x n brush: its profile along the stroke
/// (ends, and the dry brush's breaks), bristle-major.
std::vector<float> bristleProfiles(const std::vector<Bristle>& bristles,
                                   const std::vector<Noise1D>& breaks, bool dry, int n) {
  std::vector<float> along(bristles.size() * static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < bristles.size(); ++i) {
    const Bristle& b = bristles[i];
    for (int x = 0; x < n; ++x) {
      const float u = coord(x, n);
      float a =
          smoothstep(b.head, b.head + 0.08f, u) * (1.0f - smoothstep(b.tail - 0.3f, b.tail, u));
      if (dry) a *= smoothstep(0.3f, 0.45f, breaks[i]((u + 1.0f) * 0.5f));
      along[i * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)] = a;
    }
  }
  return along;
}

/// A bristle brush: a rounded rectangle along x, narrowing a little to the
/// tail, filled with thin streaks along x (one Gaussian line per bristle,
/// each with its own strength, width and length, hence ragged ends) over a
/// thinner body of paint between them. The dry variant breaks each streak,
/// lets low-frequency noise eat holes into the stroke (more towards the
/// tail) and fades the tail.
cv::Mat bristleBrush(int size, const BristleStyle& style) {
  const int n = size * supersampleFactor(size);
  SplitMix64 rng(style.seed);
  const float halfLength = kBristleHalfLength;
  const float h = style.halfWidth;
  const float corner = 0.6f * h;
  std::vector<Noise1D> breaks;
  const std::vector<Bristle> bristles = drawBristles(style, rng, breaks);
  const std::vector<float> along = bristleProfiles(bristles, breaks, style.dry, n);

  // The paint's density varies slowly along x and fast across y (streaks);
  // the dry brush's holes are elongated along x too.
  const cv::Mat streaks = smoothNoise({n, n}, 4, 2 * style.bristles, rng.next());
  const cv::Mat holes = smoothNoise({n, n}, 4, 26, rng.next());

  cv::Mat canvas(n, n, CV_32F);
  std::vector<std::pair<std::size_t, float>> near;
  for (int y = 0; y < n; ++y) {
    const float v = coord(y, n);
    // The bristles that reach this row (within 4 sigma) and their weight.
    near.clear();
    for (std::size_t i = 0; i < bristles.size(); ++i) {
      const float d = (v - bristles[i].v) / bristles[i].sigma;
      if (std::abs(d) < 4.0f) near.emplace_back(i, bristles[i].strength * std::exp(-0.5f * d * d));
    }
    float* row = canvas.ptr<float>(y);
    const float* s = streaks.ptr<float>(y);
    const float* hole = holes.ptr<float>(y);
    for (int x = 0; x < n; ++x) {
      const float u = coord(x, n);
      const float along01 = (u + 1.0f) * 0.5f;
      // Rounded rectangle (signed distance), narrowing a little to the tail.
      const float hw = h * (1.0f - 0.25f * smoothstep(0.1f, 1.0f, u));
      const float qx = std::abs(u) - (halfLength - corner), qy = std::abs(v) - (hw - corner);
      const float outside = std::hypot(std::max(qx, 0.0f), std::max(qy, 0.0f));
      const float sdf = outside + std::min(std::max(qx, qy), 0.0f) - corner;
      const float envelope = 1.0f - smoothstep(-0.04f, 0.0f, sdf);
      if (envelope <= 0.0f) {
        row[x] = 0.0f;
        continue;
      }
      float lines = 0.0f;
      for (const auto& [i, w] : near)
        lines += w * along[i * static_cast<std::size_t>(n) + static_cast<std::size_t>(x)];
      // The body ends before the envelope: the ends are bristles alone.
      const float bodyEnds =
          smoothstep(-halfLength, -halfLength + 0.1f, u) * (1.0f - smoothstep(0.4f, 0.8f, u));
      float paint = (style.body * bodyEnds + 0.8f * lines) * (0.7f + 0.5f * s[x]);
      if (style.dry) {
        // Holes: low-frequency noise eats into the stroke, more towards the tail.
        paint *= smoothstep(0.3f, 0.45f, hole[x] + 0.28f - 0.4f * along01);
        paint *= 1.0f - 0.5f * along01;
      }
      row[x] = envelope * std::min(paint, 1.0f);
    }
  }
  return finish(canvas, size);
}

cv::Mat flatBrush(int size) {
  return bristleBrush(size, {0x466C6174ull /* "Flat" */, 48, 0.46f, 0.3f, 0.3f, 0.2f, false});
}

cv::Mat dryBrush(int size) {
  return bristleBrush(size, {0x447279ull /* "Dry" */, 44, 0.44f, 0.15f, 0.5f, 0.35f, true});
}

struct Builtin {
  const char* name;
  cv::Mat (*make)(int size);
};
constexpr std::array<Builtin, 3> kBuiltins{{
    {"round", roundBrush},
    {"flat", flatBrush},
    {"dry", dryBrush},
}};

std::string builtinBrushList() {
  std::string s;
  for (const Builtin& b : kBuiltins) s += (s.empty() ? "" : ", ") + std::string(b.name);
  return s;
}

/// A brush file: alpha from its alpha channel, else its luminance inverted
/// (dark = paint), fitted into the cell keeping its aspect (letterboxed)
/// inside a one-pixel empty border.
cv::Mat fileBrush(const std::string& path, int size) {
  cv::Mat image;
  try {
    image = readImage(path);  // throws pbpr::Error naming the file
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot read this image (" + e.err + ")");
  }
  cv::Mat img8;
  switch (image.depth()) {
    case CV_8U: img8 = image; break;
    case CV_16U: image.convertTo(img8, CV_8U, 1.0 / 257.0); break;
    case CV_32F:
    case CV_64F: image.convertTo(img8, CV_8U, 255.0); break;
    default: throw Error(path + ": unsupported pixel depth for a brush (use an 8- or 16-bit PNG)");
  }
  cv::Mat alpha;
  switch (img8.channels()) {
    case 1: cv::subtract(cv::Scalar::all(255), img8, alpha); break;
    case 2: cv::extractChannel(img8, alpha, 1); break;  // grey + alpha
    case 3:
      cv::cvtColor(img8, alpha, cv::COLOR_BGR2GRAY);
      cv::subtract(cv::Scalar::all(255), alpha, alpha);
      break;
    case 4: cv::extractChannel(img8, alpha, 3); break;
    default: throw Error(path + ": a brush image needs 1 to 4 channels");
  }
  double maxVal = 0.0;
  cv::minMaxLoc(alpha, nullptr, &maxVal);
  if (maxVal <= 0.0)
    throw Error(path + ": the brush has no paint (alpha is 0 everywhere" +
                std::string(img8.channels() == 4 ? ")" : "; white is no paint, dark is paint)"));

  const int inner = size - 2;
  const double scale =
      static_cast<double>(inner) / static_cast<double>(std::max(alpha.cols, alpha.rows));
  const int w = std::clamp(static_cast<int>(std::lround(alpha.cols * scale)), 1, inner);
  const int h = std::clamp(static_cast<int>(std::lround(alpha.rows * scale)), 1, inner);
  cv::Mat fitted;
  cv::resize(alpha, fitted, cv::Size(w, h), 0, 0, scale < 1.0 ? cv::INTER_AREA : cv::INTER_CUBIC);
  cv::Mat out = cv::Mat::zeros(size, size, CV_8U);
  fitted.copyTo(out(cv::Rect((size - w) / 2, (size - h) / 2, w, h)));
  return out;
}

void checkBrushSize(int size) {
  if (size < kMinBrushSize || size > kMaxBrushSize) {
    throw UsageError("brush size " + std::to_string(size) + " is out of range (" +
                     std::to_string(kMinBrushSize) + " to " + std::to_string(kMaxBrushSize) + ")");
  }
}

}  // namespace

std::vector<std::string> builtinBrushNames() {
  std::vector<std::string> names;
  for (const Builtin& b : kBuiltins) names.emplace_back(b.name);
  return names;
}

cv::Mat makeBrush(const std::string& nameOrPath, int size) {
  checkBrushSize(size);
  for (const Builtin& b : kBuiltins) {
    if (nameOrPath == b.name) return b.make(size);
  }
  namespace fs = std::filesystem;
  const fs::path p(nameOrPath);
  std::error_code ec;
  const bool looksLikePath =
      nameOrPath.find('/') != std::string::npos || p.has_extension() || fs::exists(p, ec);
  if (nameOrPath.empty() || !looksLikePath) {
    throw UsageError("unknown brush '" + nameOrPath + "': use one of " + builtinBrushList() +
                     " or the path of a PNG file");
  }
  return fileBrush(nameOrPath, size);
}

BrushAtlas makeBrushAtlas(const std::vector<std::string>& brushes, int size) {
  if (brushes.empty()) throw UsageError("a brush atlas needs at least one brush");
  BrushAtlas atlas;
  atlas.cellSize = size;
  atlas.names = brushes;
  checkBrushSize(size);
  atlas.image = cv::Mat::zeros(size, size * static_cast<int>(brushes.size()), CV_8U);
  for (std::size_t i = 0; i < brushes.size(); ++i) {
    makeBrush(brushes[i], size)
        .copyTo(atlas.image(cv::Rect(static_cast<int>(i) * size, 0, size, size)));
  }
  return atlas;
}

}  // namespace pbpr
