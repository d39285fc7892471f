// writePointCloudLas: a cloud as a LAS or LAZ file. The header's bounds
// and counts are known once every record is packed, so a placeholder
// header is written first and the real one over it at the end; all of it
// into a temporary file renamed into place when complete.
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/formats/las/las_writer.h"
#include "io/formats/laz/laz_writer.h"
#include "sys/temporary_file.h"

namespace pbpr {
namespace {

namespace fs = std::filesystem;

std::string lowerName(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name;
}

bool endsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// Writes through one FILE, every failure an Error naming the output.
class Output {
 public:
  Output(const std::string& path, std::FILE* file) : path_(path), file_(file) {}

  void write(const void* data, std::size_t bytes) {
    if (bytes == 0) return;
    errno = 0;
    if (std::fwrite(data, 1, bytes, file_) != bytes) fail("writing failed");
    at_ += bytes;
  }
  void write(const std::vector<std::uint8_t>& bytes) { write(bytes.data(), bytes.size()); }
  /// Overwrites bytes already written at `offset`, then returns to the end.
  void patch(std::uint64_t offset, const std::vector<std::uint8_t>& bytes) {
    errno = 0;
    if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0) fail("seeking failed");
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("writing failed");
    if (std::fseek(file_, 0, SEEK_END) != 0) fail("seeking failed");
  }
  std::uint64_t position() const { return at_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const char* what) const {
    throw Error(path_ + ": " + what + ": " + std::strerror(errno != 0 ? errno : EIO));
  }

 private:
  std::string path_;
  std::FILE* file_;
  std::uint64_t at_ = 0;
};

io::LasRecordStats writeRecords(Output& out, const PointCloud& cloud,
                                const io::LasRecordPlan& plan) {
  constexpr std::size_t kBlockPoints = 1 << 16;
  std::vector<std::uint8_t> block(kBlockPoints * plan.recordLength);
  io::LasRecordStats stats;
  for (std::size_t begin = 0; begin < cloud.size(); begin += kBlockPoints) {
    const std::size_t end = std::min(cloud.size(), begin + kBlockPoints);
    stats.merge(io::packLasRecords(cloud, plan, begin, end, block.data()));
    out.write(block.data(), (end - begin) * plan.recordLength);
  }
  return stats;
}

// The LAZ point data: the chunk table's offset, the chunks, the table.
io::LasRecordStats writeChunks(Output& out, const PointCloud& cloud, const io::LasRecordPlan& plan,
                               unsigned threads) {
  const std::vector<io::laz::Item> items = io::laz::itemsForPointFormat(plan.pointFormat);
  const std::uint64_t tableOffsetAt = out.position();
  const std::int64_t unknown = -1;
  out.write(&unknown, sizeof unknown);
  const std::size_t perChunk = io::laz::kDefaultChunkPoints;
  const std::size_t chunks = (cloud.size() + perChunk - 1) / perChunk;
  std::vector<io::LasRecordStats> stats(chunks);
  std::vector<io::laz::ChunkEntry> table(chunks);
  const auto pack = [&](std::size_t k, std::vector<std::uint8_t>& records) {
    const std::size_t begin = k * perChunk, end = std::min(cloud.size(), begin + perChunk);
    records.resize((end - begin) * plan.recordLength);
    stats[k] = io::packLasRecords(cloud, plan, begin, end, records.data());
    return static_cast<std::uint32_t>(end - begin);
  };
  const auto take = [&](std::size_t k, std::uint32_t points, const std::vector<std::uint8_t>& b) {
    out.write(b);
    table[k] = {points, b.size()};
  };
  try {
    io::laz::encodeChunksInOrder(items, chunks, pack, take, threads);
  } catch (const io::laz::CodecError& e) {
    throw Error(out.path() + ": LAZ encoding failed: " + e.what());
  }
  const std::int64_t tableOffset = static_cast<std::int64_t>(out.position());
  out.write(io::laz::chunkTableBytes(table, false));
  std::vector<std::uint8_t> offsetBytes(sizeof tableOffset);
  std::memcpy(offsetBytes.data(), &tableOffset, sizeof tableOffset);
  out.patch(tableOffsetAt, offsetBytes);
  io::LasRecordStats all;
  for (const io::LasRecordStats& s : stats) all.merge(s);
  return all;
}

void checkTarget(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(target, ec)) throw Error(path + ": is a folder");
  if (endsWith(lowerName(path), ".copc.laz"))
    throw UsageError(path + ": COPC is written by its own writer, not as a plain LAZ file");
}

io::LasQuantization quantizationFor(const PointCloud& cloud, const LasWriteOptions& options) {
  const io::LasQuantization kept{options.scale, options.offset};
  if (options.keepQuantization && io::lasQuantizationFits(kept, cloud)) return kept;
  return io::chooseLasQuantization(cloud);
}

}  // namespace

void writePointCloudLas(const std::string& path, const PointCloud& cloud,
                        const LasWriteOptions& options) {
  checkTarget(path);
  cloud.validate();
  const bool laz = endsWith(lowerName(path), ".laz");
  const int format = io::chooseLasPointFormat(path, cloud, options.pointFormat);
  const io::LasRecordPlan plan = io::planLasRecords(cloud, format, quantizationFor(cloud, options));
  if (format < 6 && cloud.size() > 0xffffffffu)
    throw Error(path + ": " + std::to_string(cloud.size()) + " points are more than LAS 1.2's " +
                "32-bit count holds: write point format 6 or 7 (LAS 1.4)");

  io::LasHeaderFields header;
  header.versionMinor = io::lasVersionMinorFor(format);
  header.pointFormat = format;
  header.recordLength = plan.recordLength;
  header.compressed = laz;
  header.quantization = plan.quantization;
  std::vector<std::uint8_t> vlrs;
  if (laz) {
    vlrs = io::laz::laszipVlr(io::laz::itemsForPointFormat(format), io::laz::kDefaultChunkPoints);
    header.vlrCount = 1;
  }
  const std::size_t headerSize = io::lasHeaderSize(header.versionMinor);
  header.pointDataOffset = static_cast<std::uint32_t>(headerSize + vlrs.size());

  sys::TemporaryFile tmp{fs::path(path)};
  std::FILE* file = tmp.open();
  if (file == nullptr) {
    const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : ".";
    throw Error(path + ": cannot write in " + dir.string() + ": " + std::strerror(errno));
  }
  Output out(path, file);
  out.write(std::vector<std::uint8_t>(headerSize, 0));
  out.write(vlrs);
  header.stats =
      laz ? writeChunks(out, cloud, plan, options.threads) : writeRecords(out, cloud, plan);
  out.patch(0, io::lasHeaderBytes(path, header));
  errno = 0;
  if (!tmp.close()) out.fail("writing failed");
  std::error_code ec;
  tmp.renameTo(fs::path(path), ec);
  if (ec) throw Error(path + ": cannot move the finished file into place: " + ec.message());
}

}  // namespace pbpr
