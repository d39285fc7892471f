// The LAZ reader: the container checked (laz_file.h), then the chunks
// decoded in parallel (laz_chunk_reader.h) and their records handed in
// file order to the LAS reader's record decoder (las_records.h), so that
// every point and attribute comes out as the .las of the same records
// gives it. The point14 layers the cloud does not keep (near infrared,
// wave packets, extra bytes) are skipped unread.
#include <pbpr/error.h>

#include <algorithm>

#include "io/formats/las/las_header.h"
#include "io/formats/las/las_records.h"
#include "io/formats/laz/laz_chunk_reader.h"
#include "io/formats/laz/laz_file.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "sys/memory.h"

namespace pbpr::io {
namespace {

// The layers of a point14 record that the record decoder does not read
// for a sink that takes `a`.
laz::LayerSkip layersNotRead(const SinkAttributes& a) {
  laz::LayerSkip skip;
  skip.gpsTime = !a.gpsTime;
  skip.rgb = !a.color;
  skip.nir = true;
  skip.wavepacket = true;
  skip.extraBytes = true;
  return skip;
}

template <class Sink>
void readChunks(const laz::LazFile& f, const laz::LayerSkip& skip, LasDecoder& decoder,
                const ReadContext& context, Sink& sink, const char* stage) {
  laz::ChunkReader chunks(f, skip);
  context.report(f.path, stage, f.las.pointDataOffset, f.las.fileSize);
  for (std::size_t k = 0; k < f.chunks.size(); ++k) {
    const laz::Chunk& c = f.chunks[k];
    const std::uint8_t* records = chunks.records(k);
    decoder.decode(reinterpret_cast<const char*>(records), static_cast<std::size_t>(c.points),
                   sink);
    context.report(f.path, stage, c.offset + c.bytes, f.las.fileSize);
  }
}

// Compressed points can be very small (a cloud of equal points codes in
// a fraction of a bit each), so the header's count is only bounded by the
// chunks' bytes at a generous ratio, never trusted for the reservation: a
// lying count then costs the sink's arrays nothing, and a real one past the
// ratio only grows them as it is read.
std::uint64_t reservation(const laz::LazFile& f) {
  constexpr std::uint64_t kPointsPerByte = 64;  // real LAZ: 0.1 to 0.5 points a byte
  std::uint64_t bytes = 0;
  for (const laz::Chunk& c : f.chunks) bytes += c.bytes;
  return std::min(f.las.info.headerPoints, bytes * kPointsPerByte);
}

}  // namespace

template <class Sink>
bool readLazFast(const std::string& path, ReadContext& context, Sink& sink) {
  const laz::LazFile f = laz::openLazFile(path);
  const LasHeaderInfo& i = f.las.info;
  laz::addLazMetadata(f, context);
  const laz::LayerSkip skip = layersNotRead(lasSinkAttributes(f.las));
  sys::checkMemory(path, f.largestChunkPoints, laz::ChunkReader::bytesFor(f));
  const std::string reader =
      "LAZ " + std::to_string(i.versionMajor) + "." + std::to_string(i.versionMinor) + " (" +
      context.metadata["laz.compressor"] + ", LASzip " + context.metadata["laz.version"] + ")";
  readLasPoints(path, f.las, reservation(f), reader, context, sink,
                [&](LasDecoder& decoder, const char* stage) {
                  readChunks(f, skip, decoder, context, sink, stage);
                });
  return true;
}

template bool readLazFast<CloudSink>(const std::string&, ReadContext&, CloudSink&);
template bool readLazFast<ScanSink>(const std::string&, ReadContext&, ScanSink&);

}  // namespace pbpr::io
