// The LAZ container's writing side (laz_writer.h), after LASzip's
// `design/specification.rst`: the laszip VLR's payload (34 bytes, then 6 a
// item) and the chunk table that follows the chunks.
#include "io/formats/laz/laz_writer.h"

#include "io/formats/las/las_writer.h"
#include "io/formats/laz/point14_items.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

namespace pbpr::io::laz {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "LAZ is little endian; so is this machine");

template <typename T>
void append(std::vector<std::uint8_t>& out, T v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof v);
  std::memcpy(out.data() + at, &v, sizeof v);
}

// The laszip VLR's payload: the version of LASzip whose bitstream it is
// (3.4 revision 3 writes the items below), no options.
constexpr std::uint8_t kLaszipMajor = 3, kLaszipMinor = 4;
constexpr std::uint16_t kLaszipRevision = 3;
constexpr std::uint16_t kArithmeticCoder = 0;

bool layered(const std::vector<Item>& items) {
  return std::any_of(items.begin(), items.end(),
                     [](const Item& i) { return i.type == ItemType::Point14; });
}

struct EncodedChunk {
  std::uint32_t points = 0;
  std::vector<std::uint8_t> records, bytes;
};

}  // namespace

std::vector<Item> itemsForPointFormat(int pointFormat, int extraBytes) {
  std::vector<Item> items;
  const bool gps = pointFormat == 1 || pointFormat == 3 || pointFormat == 4 || pointFormat == 5;
  const bool rgb = pointFormat == 2 || pointFormat == 3 || pointFormat == 5;
  if (pointFormat >= 0 && pointFormat <= 5) {
    items.push_back({ItemType::Point10, 20, 2});
    if (gps) items.push_back({ItemType::GpsTime11, 8, 2});
    if (rgb) items.push_back({ItemType::Rgb12, 6, 2});
    if (pointFormat == 4 || pointFormat == 5) items.push_back({ItemType::Wavepacket13, 29, 1});
    if (extraBytes > 0)
      items.push_back({ItemType::Byte, static_cast<std::uint16_t>(extraBytes), 2});
  } else if (pointFormat <= 10) {
    items = layeredItems(pointFormat, static_cast<std::uint16_t>(std::max(extraBytes, 0)));
  } else {
    throw CodecError("point format " + std::to_string(pointFormat) + " has no LAZ items");
  }
  return items;
}

std::vector<std::uint8_t> laszipVlr(const std::vector<Item>& items, std::uint32_t chunkSize) {
  std::vector<std::uint8_t> payload;
  const Compressor compressor =
      layered(items) ? Compressor::LayeredChunked : Compressor::PointwiseChunked;
  append<std::uint16_t>(payload, static_cast<std::uint16_t>(compressor));
  append<std::uint16_t>(payload, kArithmeticCoder);
  append<std::uint8_t>(payload, kLaszipMajor);
  append<std::uint8_t>(payload, kLaszipMinor);
  append<std::uint16_t>(payload, kLaszipRevision);
  append<std::uint32_t>(payload, 0);  // options
  append<std::uint32_t>(payload, chunkSize);
  append<std::int64_t>(payload, -1);  // special EVLRs: none
  append<std::int64_t>(payload, -1);
  append<std::uint16_t>(payload, static_cast<std::uint16_t>(items.size()));
  for (const Item& i : items) {
    append<std::uint16_t>(payload, static_cast<std::uint16_t>(i.type));
    append<std::uint16_t>(payload, i.size);
    append<std::uint16_t>(payload, i.version);
  }
  return lasVlrBytes("laszip encoded", 22204, "by libpbpr", payload);
}

std::vector<std::uint8_t> chunkTableBytes(const std::vector<ChunkEntry>& entries, bool variable) {
  std::vector<std::uint8_t> out;
  append<std::uint32_t>(out, 0);  // version
  append<std::uint32_t>(out, static_cast<std::uint32_t>(entries.size()));
  encodeChunkTable(entries, variable, out);
  return out;
}

void encodeChunksInOrder(const std::vector<Item>& items, std::size_t chunks, const PackChunk& pack,
                         const TakeChunk& take, unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(chunks, 1)));
  // A batch of a few chunks per thread: workers take its chunks in turn,
  // then the calling thread hands them on in order; memory stays at one
  // batch of records and bytes.
  const std::size_t batch = 2 * static_cast<std::size_t>(threads);
  std::vector<EncodedChunk> slots(batch);
  for (std::size_t first = 0; first < chunks; first += batch) {
    const std::size_t n = std::min(batch, chunks - first);
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failureMutex;
    const auto work = [&] {
      for (std::size_t k; (k = next.fetch_add(1)) < n;) {
        try {
          EncodedChunk& c = slots[k];
          c.points = pack(first + k, c.records);
          c.bytes.clear();
          encodeChunk(items, c.records.data(), c.points, c.bytes);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(failureMutex);
          if (!failure) failure = std::current_exception();
          next = n;
        }
      }
    };
    std::vector<std::thread> workers;
    for (unsigned t = 1; t < std::min<std::size_t>(threads, n); ++t) workers.emplace_back(work);
    work();
    for (std::thread& w : workers) w.join();
    if (failure) std::rethrow_exception(failure);
    for (std::size_t k = 0; k < n; ++k) take(first + k, slots[k].points, slots[k].bytes);
  }
}

}  // namespace pbpr::io::laz
