// Palettes from exemplar images: k-means in CIELAB with a fixed seed, the
// clusters ordered by their share of the image.

#include <pbpr/error.h>
#include <pbpr/painterly.h>
#include <pbpr/palette.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <system_error>

#include "../assets.h"
#include "../image/srgb.h"
#include "../modules/codecs_module.h"

namespace pbpr {

namespace {

constexpr int kMaxPaletteColors = 32;
constexpr int kMaxExemplarSide = 192;  // k-means on at most 192 x 192 pixels
constexpr std::uint64_t kKmeansSeed = 0x5eed0f9a1e77eULL;

// D65 white in XYZ, and linear sRGB to XYZ (IEC 61966-2-1).
const glm::vec3 kWhite{0.95047f, 1.0f, 1.08883f};

float labF(float t) {
  constexpr float d = 6.0f / 29.0f;
  return t > d * d * d ? std::cbrt(t) : t / (3.0f * d * d) + 4.0f / 29.0f;
}

float labFInverse(float f) {
  constexpr float d = 6.0f / 29.0f;
  return f > d ? f * f * f : 3.0f * d * d * (f - 4.0f / 29.0f);
}

std::string builtinPaletteList() {
  std::string list;
  for (const std::string& n : builtinPaletteNames()) list += (list.empty() ? "" : ", ") + n;
  return list;
}

// The exemplar as 8-bit BGR: a built-in one from the embedded assets, else
// the file.
cv::Mat readExemplar(const std::string& image) {
  const std::string_view embedded = assets::find("palettes/" + image + ".ppm");
  if (!embedded.empty()) {
    const cv::Mat bytes(1, static_cast<int>(embedded.size()), CV_8U,
                        const_cast<char*>(embedded.data()));
    return modules::codecs().decode(bytes, cv::IMREAD_COLOR);
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(image, ec)) {
    throw Error("palette image " + image +
                ": no such file (nor a built-in exemplar: " + builtinPaletteList() + ")");
  }
  if (fs::is_directory(image, ec)) throw Error("palette image " + image + ": is a folder");
  if (!fs::is_regular_file(image, ec)) {
    throw Error("palette image " + image + ": not a regular file (a device or a pipe?)");
  }
  if (fs::file_size(image, ec) == 0 && !ec) throw Error("palette image " + image + ": empty file");
  cv::Mat bgr = modules::codecs().read(image, cv::IMREAD_COLOR);
  if (bgr.empty()) {
    throw Error("palette image " + image +
                ": not an image that can be read (PNG, JPEG, TIFF, BMP, PPM, ...)");
  }
  return bgr;
}

// Every pixel of `bgr` (reduced to at most kMaxExemplarSide a side) in CIELAB,
// one row each.
cv::Mat labSamples(const cv::Mat& bgr) {
  cv::Mat small = bgr;
  const int side = std::max(bgr.cols, bgr.rows);
  if (side > kMaxExemplarSide) {
    const double f = static_cast<double>(kMaxExemplarSide) / side;
    cv::resize(bgr, small, cv::Size(), f, f, cv::INTER_AREA);
  }
  cv::Mat samples(small.rows * small.cols, 3, CV_32F);
  int row = 0;
  for (int y = 0; y < small.rows; ++y) {
    for (int x = 0; x < small.cols; ++x, ++row) {
      const cv::Vec3b p = small.at<cv::Vec3b>(y, x);
      const glm::vec3 srgb(p[2] / 255.0f, p[1] / 255.0f, p[0] / 255.0f);
      const glm::vec3 lab = labFromLinear(srgbToLinear(srgb));
      for (int c = 0; c < 3; ++c) samples.at<float>(row, c) = lab[c];
    }
  }
  return samples;
}

}  // namespace

std::vector<std::string> builtinPaletteNames() {
  std::vector<std::string> names;
  constexpr std::string_view prefix = "palettes/";
  for (std::string_view n : assets::names()) {
    if (n.substr(0, prefix.size()) != prefix) continue;
    n.remove_prefix(prefix.size());
    names.emplace_back(n.substr(0, n.rfind('.')));
  }
  return names;
}

glm::vec3 labFromLinear(const glm::vec3& c) {
  const glm::vec3 xyz{0.4124564f * c.r + 0.3575761f * c.g + 0.1804375f * c.b,
                      0.2126729f * c.r + 0.7151522f * c.g + 0.0721750f * c.b,
                      0.0193339f * c.r + 0.1191920f * c.g + 0.9503041f * c.b};
  const float fx = labF(xyz.x / kWhite.x);
  const float fy = labF(xyz.y / kWhite.y);
  const float fz = labF(xyz.z / kWhite.z);
  return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

glm::vec3 linearFromLab(const glm::vec3& lab) {
  const float fy = (lab.x + 16.0f) / 116.0f;
  const glm::vec3 xyz{kWhite.x * labFInverse(fy + lab.y / 500.0f), kWhite.y * labFInverse(fy),
                      kWhite.z * labFInverse(fy - lab.z / 200.0f)};
  return {3.2404542f * xyz.x - 1.5371385f * xyz.y - 0.4985314f * xyz.z,
          -0.9692660f * xyz.x + 1.8760108f * xyz.y + 0.0415560f * xyz.z,
          0.0556434f * xyz.x - 0.2040259f * xyz.y + 1.0572252f * xyz.z};
}

Palette extractPalette(const std::string& image, int k) {
  if (k < 1 || k > kMaxPaletteColors) {
    throw UsageError("painterly.palette.colors must be 1.." + std::to_string(kMaxPaletteColors) +
                     ", got " + std::to_string(k));
  }
  if (image.empty()) throw UsageError("painterly.palette.image is empty: name an image file");
  const cv::Mat samples = labSamples(readExemplar(image));
  if (samples.rows < k) {
    throw Error("palette image " + image + ": " + std::to_string(samples.rows) +
                " pixels, fewer than the " + std::to_string(k) + " colours asked for");
  }
  // cv::kmeans draws its k-means++ centres from cv::theRNG(): seeded here
  // (and put back), so that an image gives the same palette every run.
  cv::RNG& rng = cv::theRNG();
  const std::uint64_t saved = rng.state;
  rng.state = kKmeansSeed;
  cv::Mat labels;
  cv::Mat centres;
  cv::kmeans(samples, k, labels,
             cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 0.01), 3,
             cv::KMEANS_PP_CENTERS, centres);
  rng.state = saved;
  std::vector<int> counts(static_cast<std::size_t>(k), 0);
  for (int i = 0; i < labels.rows; ++i) ++counts[static_cast<std::size_t>(labels.at<int>(i))];
  std::vector<int> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (counts[a] != counts[b]) return counts[a] > counts[b];
    return centres.at<float>(a, 0) < centres.at<float>(b, 0);
  });
  Palette palette;
  for (int i : order) {
    const glm::vec3 centre(centres.at<float>(i, 0), centres.at<float>(i, 1),
                           centres.at<float>(i, 2));
    // A mean in CIELAB may lie a little outside sRGB: the colour is clamped
    // into it, and its CIELAB is the clamped colour's, so that the strokes
    // are matched against the colour they are pulled to.
    const glm::vec3 srgb = linearToSrgb(linearFromLab(centre));
    palette.colors.push_back(srgb);
    palette.lab.push_back(labFromLinear(srgbToLinear(srgb)));
    palette.shares.push_back(static_cast<float>(counts[static_cast<std::size_t>(i)]) /
                             static_cast<float>(labels.rows));
  }
  return palette;
}

Palette resolvePalette(const PaletteSettings& settings) {
  settings.validate();
  if (!settings.active()) return {};
  if (settings.image.empty()) {
    throw UsageError("painterly.palette.strength " + std::to_string(settings.strength) +
                     " needs painterly.palette.image: a built-in exemplar (" +
                     builtinPaletteList() + ") or an image file (--palette-from)");
  }
  return extractPalette(settings.image, settings.colors);
}

}  // namespace pbpr
