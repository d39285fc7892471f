// LAS point records and public headers from a PointCloud (las_writer.h),
// after the LAS 1.4 specification (R15): the header of table 3 (1.2 ends at
// byte 227), point formats 1 and 3 (tables 8 and 10), 6 and 7 (tables 13
// and 14).
#include "io/formats/las/las_writer.h"

#include <pbpr/error.h>
#include <pbpr/version.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace pbpr::io {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "LAS is little endian; so is this machine");

template <typename T>
void put(std::uint8_t* out, std::size_t at, T v) {
  std::memcpy(out + at, &v, sizeof v);
}

void putText(std::uint8_t* out, std::size_t at, const std::string& text, std::size_t width) {
  std::memcpy(out + at, text.data(), std::min(text.size(), width));
}

// The largest number of int32 steps a coordinate may span (a margin below
// 2^31 for the rounding of the last step).
constexpr double kMaxSteps = 2147483000.0;

glm::dvec3 worldMin(const PointCloud& cloud) {
  return cloud.origin + glm::dvec3(cloud.bounds().min);
}
glm::dvec3 worldMax(const PointCloud& cloud) {
  return cloud.origin + glm::dvec3(cloud.bounds().max);
}

// The spacing of floats at the cloud's largest origin-relative coordinate.
double floatResolution(const PointCloud& cloud) {
  const Bounds b = cloud.bounds();
  const glm::vec3 m = glm::max(glm::abs(b.min), glm::abs(b.max));
  const float largest = std::max({m.x, m.y, m.z});
  return std::nextafter(largest, std::numeric_limits<float>::infinity()) - largest;
}

bool fitsSteps(const LasQuantization& q, const glm::dvec3& lo, const glm::dvec3& hi) {
  for (int k = 0; k < 3; ++k) {
    const double a = (lo[k] - q.offset[k]) / q.scale[k], b = (hi[k] - q.offset[k]) / q.scale[k];
    if (!(std::abs(a) < kMaxSteps && std::abs(b) < kMaxSteps)) return false;
  }
  return true;
}

std::int32_t quantize(double world, double offset, double scale) {
  return static_cast<std::int32_t>(std::llround((world - offset) / scale));
}

// 1 when the values are LAS's own (whole numbers in 0..65535), else the
// factor that maps 0..max(1, largest) onto 0..65535.
double intensityScaleOf(const std::vector<float>& values) {
  float largest = 0.0f;
  bool whole = true;
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    largest = std::max(largest, v);
    whole = whole && v >= 0.0f && v <= 65535.0f && v == std::floor(v);
  }
  return whole ? 1.0 : 65535.0 / std::max(1.0, static_cast<double>(largest));
}

std::uint16_t intensityOf(float v, double scale) {
  if (!(v > 0.0f)) return 0;  // also NaN
  return static_cast<std::uint16_t>(std::min(65535.0, std::round(v * scale)));
}

std::uint16_t channel16(std::uint8_t c) {
  return static_cast<std::uint16_t>(c * 257);  // 255 -> 65535: full scale stays full scale
}

}  // namespace

LasQuantization chooseLasQuantization(const PointCloud& cloud) {
  LasQuantization q;
  const glm::dvec3 lo = worldMin(cloud), hi = worldMax(cloud);
  double scale = 1e-9;
  while (scale < floatResolution(cloud)) scale *= 10.0;
  q.offset = glm::floor(lo);
  q.scale = glm::dvec3(scale);
  while (!fitsSteps(q, lo, hi)) q.scale *= 10.0;
  return q;
}

bool lasQuantizationFits(const LasQuantization& q, const PointCloud& cloud) {
  for (int k = 0; k < 3; ++k) {
    if (!(q.scale[k] > 0.0) || !std::isfinite(q.scale[k]) || !std::isfinite(q.offset[k]))
      return false;
  }
  // A float position is within half its resolution of the value it was
  // read from; a quarter step of margin leaves the rounding to the record's
  // integer unchanged.
  const double resolution = floatResolution(cloud);
  const double finest = std::min({q.scale.x, q.scale.y, q.scale.z});
  return resolution <= 0.5 * finest && fitsSteps(q, worldMin(cloud), worldMax(cloud));
}

int chooseLasPointFormat(const std::string& path, const PointCloud& cloud, int requested) {
  if (requested != 0 && requested != 1 && requested != 3 && requested != 6 && requested != 7)
    throw UsageError(path + ": point format " + std::to_string(requested) +
                     " is not written: 1, 3, 6 or 7 (0: automatic)");
  const auto largest = [](const std::vector<std::uint8_t>& v) {
    return v.empty() ? 0 : static_cast<int>(*std::max_element(v.begin(), v.end()));
  };
  const int topClass = largest(cloud.classifications), topReturn = largest(cloud.returnNumbers);
  const bool legacyHolds = topClass <= 31 && topReturn <= 7;
  if (requested == 0) {
    if (legacyHolds) return cloud.hasColor() ? 3 : 1;
    return cloud.hasColor() ? 7 : 6;
  }
  if (requested < 6 && !legacyHolds)
    throw Error(path + ": point format " + std::to_string(requested) + " holds classes up to 31 " +
                "and return numbers up to 7; the cloud has class " + std::to_string(topClass) +
                " and return number " + std::to_string(topReturn) + ": write format " +
                (requested == 3 ? "7" : "6"));
  return requested;
}

LasRecordPlan planLasRecords(const PointCloud& cloud, int pointFormat,
                             const LasQuantization& quantization) {
  LasRecordPlan plan;
  plan.pointFormat = pointFormat;
  switch (pointFormat) {
    case 1: plan.recordLength = 28; break;
    case 3: plan.recordLength = 34; break;
    case 6: plan.recordLength = 30; break;
    case 7: plan.recordLength = 36; break;
    default: throw Error("point format " + std::to_string(pointFormat) + " is not written");
  }
  plan.quantization = quantization;
  plan.intensityScale = intensityScaleOf(cloud.intensities);
  return plan;
}

void LasRecordStats::merge(const LasRecordStats& other) {
  if (other.points == 0) return;
  min = points == 0 ? other.min : glm::min(min, other.min);
  max = points == 0 ? other.max : glm::max(max, other.max);
  points += other.points;
  for (std::size_t r = 0; r < byReturn.size(); ++r) byReturn[r] += other.byReturn[r];
}

namespace {

// Where a plan's records keep what the cloud gives.
struct RecordLayout {
  bool extended = false;  ///< formats 6-10
  bool rgb = false;
  std::size_t gpsAt = 20, rgbAt = 28;

  explicit RecordLayout(int pointFormat)
      : extended(pointFormat >= 6),
        rgb(pointFormat == 3 || pointFormat == 7),
        gpsAt(extended ? 22 : 20),
        rgbAt(extended ? 30 : 28) {}
};

// Point i of the cloud as one record at `out` (zeroed before), counted in `stats`.
void packRecord(const PointCloud& cloud, const LasRecordPlan& plan, const RecordLayout& L,
                std::size_t i, std::uint8_t* out, LasRecordStats& stats) {
  const LasQuantization& q = plan.quantization;
  const glm::dvec3 w = cloud.world(i);
  const glm::ivec3 xyz(quantize(w.x, q.offset.x, q.scale.x), quantize(w.y, q.offset.y, q.scale.y),
                       quantize(w.z, q.offset.z, q.scale.z));
  stats.min = stats.points == 0 ? xyz : glm::min(stats.min, xyz);
  stats.max = stats.points == 0 ? xyz : glm::max(stats.max, xyz);
  ++stats.points;
  put(out, 0, xyz.x);
  put(out, 4, xyz.y);
  put(out, 8, xyz.z);
  if (cloud.hasIntensity()) put(out, 12, intensityOf(cloud.intensities[i], plan.intensityScale));
  const std::uint8_t ret = cloud.hasReturnNumber() ? cloud.returnNumbers[i] : 1;
  const std::uint8_t cls = cloud.hasClassification() ? cloud.classifications[i] : 0;
  if (ret >= 1 && ret <= 15) ++stats.byReturn[ret - 1];
  // The number of returns is not kept: the point's own return number.
  if (L.extended) {
    out[14] = static_cast<std::uint8_t>((ret & 0x0f) | ((ret & 0x0f) << 4));
    out[16] = cls;
  } else {
    out[14] = static_cast<std::uint8_t>((ret & 0x07) | ((ret & 0x07) << 3));
    out[15] = static_cast<std::uint8_t>(cls & 0x1f);
  }
  put(out, L.gpsAt, cloud.hasGpsTime() ? cloud.gpsTimes[i] : 0.0);
  if (L.rgb && cloud.hasColor()) {
    const glm::u8vec3 c = cloud.colors[i];
    put(out, L.rgbAt, channel16(c.r));
    put(out, L.rgbAt + 2, channel16(c.g));
    put(out, L.rgbAt + 4, channel16(c.b));
  }
}

}  // namespace

LasRecordStats packLasRecords(const PointCloud& cloud, const LasRecordPlan& plan, std::size_t begin,
                              std::size_t end, std::uint8_t* out) {
  const RecordLayout layout(plan.pointFormat);
  LasRecordStats stats;
  std::memset(out, 0, (end - begin) * plan.recordLength);
  for (std::size_t i = begin; i < end; ++i, out += plan.recordLength)
    packRecord(cloud, plan, layout, i, out, stats);
  return stats;
}

LasRecordStats packLasRecordsOf(const PointCloud& cloud, const LasRecordPlan& plan,
                                const std::size_t* indices, std::size_t count, std::uint8_t* out) {
  const RecordLayout layout(plan.pointFormat);
  LasRecordStats stats;
  std::memset(out, 0, count * plan.recordLength);
  for (std::size_t k = 0; k < count; ++k, out += plan.recordLength)
    packRecord(cloud, plan, layout, indices[k], out, stats);
  return stats;
}

std::size_t lasHeaderSize(int versionMinor) {
  return versionMinor >= 4 ? 375 : 227;
}

std::vector<std::uint8_t> lasHeaderBytes(const std::string& path, const LasHeaderFields& f) {
  const bool v14 = f.versionMinor >= 4;
  const LasRecordStats& s = f.stats;
  std::vector<std::uint8_t> h(lasHeaderSize(f.versionMinor), 0);
  std::uint8_t* p = h.data();
  putText(p, 0, "LASF", 4);
  put<std::uint16_t>(p, 6, v14 && f.pointFormat >= 6 ? f.globalEncoding | 0x10 : f.globalEncoding);
  p[24] = 1;
  p[25] = static_cast<std::uint8_t>(f.versionMinor);
  putText(p, 26, "libpbpr", 32);
  putText(p, 58, std::string("libpbpr ") + kVersionString, 32);
  put<std::uint16_t>(p, 94, static_cast<std::uint16_t>(h.size()));
  put<std::uint32_t>(p, 96, f.pointDataOffset);
  put<std::uint32_t>(p, 100, f.vlrCount);
  p[104] = static_cast<std::uint8_t>(f.pointFormat | (f.compressed ? 0x80 : 0));
  put<std::uint16_t>(p, 105, f.recordLength);
  // Formats 6-10 leave the legacy counts 0; 1.2 has only them.
  const bool legacy = f.pointFormat < 6;
  if (legacy && s.points > std::numeric_limits<std::uint32_t>::max())
    throw Error(path + ": " + std::to_string(s.points) + " points are more than LAS 1.2's " +
                "32-bit count holds: write point format 6 or 7 (LAS 1.4)");
  if (legacy) {
    put<std::uint32_t>(p, 107, static_cast<std::uint32_t>(s.points));
    for (int r = 0; r < 5; ++r)
      put<std::uint32_t>(p, 111 + 4 * r, static_cast<std::uint32_t>(s.byReturn[r]));
  }
  const LasQuantization& q = f.quantization;
  for (int k = 0; k < 3; ++k) {
    put<double>(p, 131 + 8 * k, q.scale[k]);
    put<double>(p, 155 + 8 * k, q.offset[k]);
    put<double>(p, 179 + 16 * k, s.max[k] * q.scale[k] + q.offset[k]);
    put<double>(p, 187 + 16 * k, s.min[k] * q.scale[k] + q.offset[k]);
  }
  if (v14) {
    put<std::uint64_t>(p, 235, f.evlrOffset);
    put<std::uint32_t>(p, 243, f.evlrCount);
    put<std::uint64_t>(p, 247, s.points);
    for (int r = 0; r < 15; ++r) put<std::uint64_t>(p, 255 + 8 * r, s.byReturn[r]);
  }
  return h;
}

std::vector<std::uint8_t> lasVlrBytes(const std::string& userId, std::uint16_t recordId,
                                      const std::string& description,
                                      const std::vector<std::uint8_t>& payload) {
  if (payload.size() > std::numeric_limits<std::uint16_t>::max())
    throw Error("a VLR holds at most 65535 bytes, not " + std::to_string(payload.size()));
  std::vector<std::uint8_t> v(54 + payload.size(), 0);
  putText(v.data(), 2, userId, 16);
  put<std::uint16_t>(v.data(), 18, recordId);
  put<std::uint16_t>(v.data(), 20, static_cast<std::uint16_t>(payload.size()));
  putText(v.data(), 22, description, 32);
  if (!payload.empty()) std::memcpy(v.data() + 54, payload.data(), payload.size());
  return v;
}

}  // namespace pbpr::io
