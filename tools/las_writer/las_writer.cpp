#include "las_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace pbpr::test {
namespace {

template <typename T>
void put(std::string& out, std::size_t at, T v) {
  std::memcpy(&out[at], &v, sizeof v);
}

bool hasGps(int f) {
  return f == 1 || f >= 3;
}
int rgbOffset(int f) {
  if (f == 2) return 20;
  if (f == 3 || f == 5) return 28;
  if (f == 7 || f == 8 || f == 10) return 30;
  return -1;
}

std::size_t headerSize(int minor) {
  return minor >= 4 ? 375 : minor == 3 ? 235 : 227;
}

// A VLR header (54 bytes) and 16 payload bytes; EVLRs have a 60-byte header.
std::string vlr(bool extended) {
  std::string v(extended ? 60 : 54, '\0');
  std::memcpy(&v[2], "pbpr-tests", 10);
  put<std::uint16_t>(v, 18, 1);
  if (extended) {
    put<std::uint64_t>(v, 20, 16);
  } else {
    put<std::uint16_t>(v, 20, 16);
  }
  return v + std::string(16, 'v');
}

void record(std::string& out, std::size_t at, const LasSpec& s, const LasPoint& p) {
  const glm::dvec3 q = glm::round((p.xyz - s.offset) / s.scale);
  put<std::int32_t>(out, at, static_cast<std::int32_t>(q.x));
  put<std::int32_t>(out, at + 4, static_cast<std::int32_t>(q.y));
  put<std::int32_t>(out, at + 8, static_cast<std::int32_t>(q.z));
  put<std::uint16_t>(out, at + 12, p.intensity);
  const int f = s.pointFormat;
  if (f >= 6) {
    out[at + 14] = static_cast<char>((p.returnNumber & 0x0f) | (p.numberOfReturns << 4));
    out[at + 16] = static_cast<char>(p.classification);
    put<double>(out, at + 22, p.gpsTime);
  } else {
    out[at + 14] = static_cast<char>((p.returnNumber & 0x07) | ((p.numberOfReturns & 0x07) << 3));
    out[at + 15] = static_cast<char>(p.classification & 0x1f);
    if (hasGps(f)) put<double>(out, at + 20, p.gpsTime);
  }
  if (const int c = rgbOffset(f); c >= 0) {
    put<std::uint16_t>(out, at + c, p.rgb.r);
    put<std::uint16_t>(out, at + c + 2, p.rgb.g);
    put<std::uint16_t>(out, at + c + 4, p.rgb.b);
  }
}

std::string header(const LasSpec& s, std::uint64_t count, const glm::dvec3& lo,
                   const glm::dvec3& hi) {
  const std::size_t size = headerSize(s.versionMinor);
  std::string h(size, '\0');
  std::memcpy(&h[0], "LASF", 4);
  h[24] = 1;
  h[25] = static_cast<char>(s.versionMinor);
  std::memcpy(&h[26], "pbpr tests", 10);
  std::memcpy(&h[58], "las_writer", 10);
  put<std::uint16_t>(h, 94, static_cast<std::uint16_t>(size));
  put<std::uint32_t>(h, 96, static_cast<std::uint32_t>(size + s.vlrs * (54 + 16)));
  put<std::uint32_t>(h, 100, static_cast<std::uint32_t>(s.vlrs));
  h[104] = static_cast<char>(s.pointFormat | s.formatByteFlags);
  put<std::uint16_t>(h, 105,
                     static_cast<std::uint16_t>(lasRecordLength(s.pointFormat) + s.extraBytes));
  // LAS 1.4 leaves the legacy count 0 for formats 6 to 10.
  const bool legacyCount = (s.versionMinor < 4 || s.pointFormat < 6) && count <= 0xffffffffu;
  put<std::uint32_t>(h, 107, legacyCount ? static_cast<std::uint32_t>(count) : 0u);
  put<std::uint32_t>(h, 111, legacyCount ? static_cast<std::uint32_t>(count) : 0u);
  for (int k = 0; k < 3; ++k) {
    put<double>(h, 131 + 8 * k, s.scale[k]);
    put<double>(h, 155 + 8 * k, s.offset[k]);
    put<double>(h, 179 + 16 * k, hi[k]);
    put<double>(h, 187 + 16 * k, lo[k]);
  }
  if (s.versionMinor >= 4) {
    const std::uint64_t evlrStart =
        size + s.vlrs * (54 + 16) + count * (lasRecordLength(s.pointFormat) + s.extraBytes);
    put<std::uint64_t>(h, 235, s.evlrs > 0 ? evlrStart : 0);
    put<std::uint32_t>(h, 243, static_cast<std::uint32_t>(s.evlrs));
    put<std::uint64_t>(h, 247, count);
    put<std::uint64_t>(h, 255, count);
  }
  for (int k = 0; k < s.vlrs; ++k) h += vlr(false);
  return h;
}

// The header's bounds: the coordinates as the records store them.
void bounds(const LasSpec& s, std::uint64_t count,
            const std::function<LasPoint(std::uint64_t)>& point, glm::dvec3& lo, glm::dvec3& hi) {
  lo = hi = glm::dvec3(0.0);
  for (std::uint64_t i = 0; i < count; ++i) {
    const glm::dvec3 p = glm::round((point(i).xyz - s.offset) / s.scale) * s.scale + s.offset;
    lo = i == 0 ? p : glm::min(lo, p);
    hi = i == 0 ? p : glm::max(hi, p);
  }
}

}  // namespace

int lasRecordLength(int f) {
  static const int kSizes[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return f >= 0 && f <= 10 ? kSizes[f] : 0;
}

std::string lasBytes(const LasSpec& spec, const std::vector<LasPoint>& points) {
  const auto point = [&](std::uint64_t i) { return points[i]; };
  glm::dvec3 lo, hi;
  bounds(spec, points.size(), point, lo, hi);
  std::string out = header(spec, points.size(), lo, hi);
  const std::size_t stride =
      static_cast<std::size_t>(lasRecordLength(spec.pointFormat) + spec.extraBytes);
  const std::size_t start = out.size();
  out.resize(start + points.size() * stride, '\0');
  for (std::size_t i = 0; i < points.size(); ++i) record(out, start + i * stride, spec, points[i]);
  for (int k = 0; k < spec.evlrs; ++k) out += vlr(true);
  return out;
}

std::uint64_t writeLas(const std::string& path, const LasSpec& spec, std::uint64_t count,
                       const std::function<LasPoint(std::uint64_t)>& point) {
  glm::dvec3 lo, hi;
  bounds(spec, count, point, lo, hi);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << header(spec, count, lo, hi);
  const std::size_t stride =
      static_cast<std::size_t>(lasRecordLength(spec.pointFormat) + spec.extraBytes);
  constexpr std::uint64_t kBlock = 1 << 16;
  std::string block;
  for (std::uint64_t done = 0; done < count && out;) {
    const std::uint64_t n = std::min(kBlock, count - done);
    block.assign(static_cast<std::size_t>(n) * stride, '\0');
    for (std::uint64_t k = 0; k < n; ++k) record(block, k * stride, spec, point(done + k));
    out.write(block.data(), static_cast<std::streamsize>(block.size()));
    done += n;
  }
  for (int k = 0; k < spec.evlrs; ++k) out << vlr(true);
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write the LAS file");
  return static_cast<std::uint64_t>(std::filesystem::file_size(path));
}

}  // namespace pbpr::test
