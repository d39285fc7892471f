// A COPC node read and made points: its chunk's bytes by pread (no shared
// file position, so loads run on several threads at once), decoded by the
// LAZ codec into LAS records of format 6, 7 or 8, then positions relative
// to the source's origin with intensity, class, return number, GPS time and
// colour as the LAS reader gives them, in a seeded shuffled order.
#include "io/formats/laz/copc_source.h"

#include <fcntl.h>
#include <pbpr/error.h>
#include <pbpr/world_points.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <numeric>

#include "io/binary_values.h"
#include "io/formats/las/las_header.h"
#include "random.h"
#include "sys/memory.h"

namespace pbpr::io::copc {
namespace {

std::uint64_t keySeed(const stream::NodeKey& k) {
  detail::SplitMix64 mix((std::uint64_t(std::uint32_t(k.depth)) << 32) ^ std::uint32_t(k.x));
  detail::SplitMix64 mix2(mix.next() ^ (std::uint64_t(std::uint32_t(k.y)) << 32) ^
                          std::uint32_t(k.z));
  return mix2.next();
}

// A permutation of 0..n-1 (Fisher-Yates) seeded by the node's key: every
// prefix of the node's points in this order is a uniform subsample of them,
// whatever order the file keeps them in, and the same on every run.
std::vector<std::uint32_t> shuffledOrder(std::uint32_t n, const stream::NodeKey& key) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  detail::SplitMix64 random(keySeed(key));
  for (std::uint32_t i = n; i > 1; --i) {
    const auto j = static_cast<std::uint32_t>(random.next() % i);
    std::swap(order[i - 1], order[j]);
  }
  return order;
}

template <typename T>
T at(const std::uint8_t* r, int offset) {
  return loadRaw<T, false>(reinterpret_cast<const char*>(r) + offset);
}

void fillPoints(const CopcHeader& h, const glm::dvec3& origin, const std::uint8_t* records,
                const std::vector<std::uint32_t>& order, PointCloud& cloud) {
  const LasRecordLayout L = lasRecordLayout(h.pointFormat);
  const std::size_t n = order.size(), stride = std::size_t(h.recordLength);
  cloud.positions.resize(n);
  cloud.intensities.resize(n);
  cloud.classifications.resize(n);
  cloud.returnNumbers.resize(n);
  cloud.gpsTimes.resize(n);
  if (L.rgb >= 0) cloud.colors.resize(n);
  const glm::dvec3 shift = h.offset - origin;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* r = records + std::size_t(order[i]) * stride;
    const glm::dvec3 xyz(at<std::int32_t>(r, 0), at<std::int32_t>(r, 4), at<std::int32_t>(r, 8));
    cloud.positions[i] = glm::vec3(xyz * h.scale + shift);
    cloud.intensities[i] = static_cast<float>(at<std::uint16_t>(r, 12));
    cloud.classifications[i] = r[L.classification] & L.classMask;
    cloud.returnNumbers[i] = r[14] & L.returnMask;
    cloud.gpsTimes[i] = at<double>(r, L.gpsTime);
    if (L.rgb >= 0) {
      // 16 bits a channel, as the specification has it (a node cannot tell
      // 8-bit values in 16-bit fields from dark ones, as the LAS reader
      // does over a whole file).
      const auto channel = [&](int c) {
        return channelTo8Bit(at<std::uint16_t>(r, L.rgb + 2 * c), ChannelKind::UInt16);
      };
      cloud.colors[i] = {channel(0), channel(1), channel(2)};
    }
  }
}

}  // namespace

CopcSource::CopcSource(const std::string& path) : path_(path), header_(readCopcHeader(path)) {
  const CopcInfo& i = header_.info;
  origin_ = chooseOrigin(i.centre - glm::dvec3(i.halfSize), i.centre + glm::dvec3(i.halfSize));
  nodes_ = readHierarchy(path, header_, origin_, entries_);
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw Error(path + ": cannot open: " + std::strerror(errno));
}

CopcSource::~CopcSource() {
  if (fd_ >= 0) ::close(fd_);
}

Bounds CopcSource::bounds() const {
  Bounds b;
  glm::dvec3 lo = header_.boundsMin, hi = header_.boundsMax;
  const bool usable = std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z) && lo.x <= hi.x &&
                      lo.y <= hi.y && lo.z <= hi.z;
  if (!usable)
    nodeCell(header_.info, {0, 0, 0, 0}, lo, hi);  // the cube, when the header's box is not
  b.min = glm::vec3(lo - origin_);
  b.max = glm::vec3(hi - origin_);
  b.empty = header_.points == 0;
  return b;
}

stream::NodeAttributes CopcSource::attributes() const {
  stream::NodeAttributes a;
  a.color = header_.pointFormat >= 7;
  a.intensity = true;
  a.lidar = true;
  a.gpsTime = true;
  return a;
}

std::vector<std::uint8_t> CopcSource::readChunk(std::size_t index) const {
  const HierarchyEntry& e = entries_[index];
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(e.byteSize));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n =
        ::pread(fd_, bytes.data() + done, bytes.size() - done, static_cast<off_t>(e.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw Error(path_ + ": node " + keyText(e.key) + ": cannot read its " +
                  std::to_string(bytes.size()) + " bytes at " + std::to_string(e.offset) +
                  (n < 0 ? std::string(": ") + std::strerror(errno) : ": the file ends"));
    }
    done += std::size_t(n);
  }
  return bytes;
}

PointCloud CopcSource::load(std::size_t index) const {
  if (index >= nodes_.size()) {
    throw Error(path_ + ": node index " + std::to_string(index) + " of " +
                std::to_string(nodes_.size()) + " nodes");
  }
  PointCloud cloud;
  cloud.origin = origin_;
  cloud.name = path_;
  const HierarchyEntry& e = entries_[index];
  if (e.pointCount <= 0) return cloud;
  const auto count = static_cast<std::uint32_t>(e.pointCount);
  // A count the chunk's bytes cannot be checked against before decoding:
  // its records and points must fit in memory first.
  sys::checkMemory(path_ + " (node " + keyText(e.key) + ")", count,
                   std::uint64_t(count) * (std::uint64_t(header_.recordLength) + 40));
  const std::vector<std::uint8_t> chunk = readChunk(index);
  std::vector<std::uint8_t> records(std::size_t(count) * std::size_t(header_.recordLength));
  try {
    laz::decodeChunk(header_.items, chunk.data(), chunk.size(), count, records.data());
  } catch (const laz::CodecError& error) {
    throw Error(path_ + ": node " + keyText(e.key) + " (" + std::to_string(count) + " points, " +
                std::to_string(chunk.size()) + " bytes at " + std::to_string(e.offset) +
                "): " + error.what());
  }
  fillPoints(header_, origin_, records.data(), shuffledOrder(count, e.key), cloud);
  return cloud;
}

bool looksLikeCopc(std::string_view head) {
  if (head.size() < kLasHeaderBytes + 20 || head.substr(0, 4) != "LASF") return false;
  const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(head[i]); };
  if (byte(24) != 1 || byte(25) != 4 || !(byte(104) & 0x80)) return false;
  const std::string_view user = head.substr(kLasHeaderBytes + 2, 16);
  const unsigned record = byte(kLasHeaderBytes + 18) | (byte(kLasHeaderBytes + 19) << 8);
  return user.substr(0, 5) == std::string_view("copc\0", 5) && record == kInfoRecordId;
}

}  // namespace pbpr::io::copc

namespace pbpr::stream {

std::unique_ptr<NodeSource> openCopc(const std::string& path) {
  return std::make_unique<io::copc::CopcSource>(path);
}

}  // namespace pbpr::stream
