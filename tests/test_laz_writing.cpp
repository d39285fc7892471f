// Writing LAZ (writePointCloudLas to .laz, laz_writer.h): the round trip
// LAS -> cloud -> LAZ gives, chunk by chunk, the very records the LAS
// writer writes for the same cloud, and the same cloud read back; the
// shared LAS files and built-in clouds through it; chunks of 50,000 encoded
// on several threads give the bytes of one thread; the laszip VLR is
// LASzip's for the same point format; `pbpr-batch convert` to .laz and on
// to PLY. (LASzip's own chunk bytes for simple.las are the codec tests':
// LazPoint10.EncodingSimpleLasGivesSimpleLazChunkBytes.)
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "image_compare.h"
#include "io/formats/las/las_writer.h"
#include "io/formats/laz/laz_file.h"
#include "io/formats/laz/laz_writer.h"
#include "las_writing_common.h"
#include "run_process.h"

using namespace pbpr;
namespace fs = std::filesystem;
using test::las_writing::expectSameCloud;
using test::las_writing::floatResolution;
using test::las_writing::loadQuiet;
using test::las_writing::realLas;

namespace {

std::string scratch(const std::string& name) {
  return (fs::path(test::scratchDir("laz_writing")) / name).string();
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The point records of an uncompressed LAS file, as bytes.
std::vector<std::uint8_t> lasRecords(const std::string& path) {
  const std::vector<std::uint8_t> b = readBytes(path);
  std::uint32_t offset = 0;
  std::memcpy(&offset, b.data() + 96, 4);
  return {b.begin() + offset, b.end()};
}

// Every chunk of a LAZ file decoded, in order, as one run of records.
std::vector<std::uint8_t> lazRecords(const std::string& path) {
  const io::laz::LazFile file = io::laz::openLazFile(path);
  const std::vector<std::uint8_t> b = readBytes(path);
  const std::size_t length = file.las.info.recordLength;
  std::vector<std::uint8_t> records(file.las.info.headerPoints * length);
  for (std::size_t k = 0; k < file.chunks.size(); ++k) {
    const io::laz::Chunk& c = file.chunks[k];
    io::laz::decodeFileChunk(file, k, b.data() + c.offset, records.data() + c.firstPoint * length,
                             {});
  }
  return records;
}

}  // namespace

// LAS -> cloud -> LAZ and LAS: the LAZ file's records are the LAS file's,
// byte for byte, and both read back to the same cloud, equal to the input
// within half a step.
TEST(LazWriting, SharedFilesRoundTripRecordForRecord) {
  for (const char* name : {"simple.las", "autzen.las", "extrabytes.las", "simple1_4.las",
                           "test1_4.las", "1_4_w_evlr.las"}) {
    const std::string input = realLas(name);
    if (input.empty()) GTEST_SKIP() << "shared LAS data not found";
    const PointCloud cloud = loadQuiet(input);
    for (int format : {0, 1, 3, 6, 7}) {
      const bool legacyHolds = io::chooseLasPointFormat(name, cloud, 0) < 6;
      if ((format == 1 || format == 3) && !legacyHolds) continue;  // classes above 31
      SCOPED_TRACE(std::string(name) + " format " + std::to_string(format));
      const std::string stem = scratch("rt-" + std::to_string(format) + "-" + name);
      writePointCloudLas(stem + ".las", cloud, {format});
      writePointCloudLas(stem + ".laz", cloud, {format});
      EXPECT_TRUE(lazRecords(stem + ".laz") == lasRecords(stem + ".las"));
      const PointCloud fromLas = loadQuiet(stem + ".las"), fromLaz = loadQuiet(stem + ".laz");
      const bool colour = format == 3 || format == 7 || (format == 0 && cloud.hasColor());
      expectSameCloud(fromLas, fromLaz, 0.0, colour);
      const double step = io::chooseLasQuantization(cloud).scale.x;
      expectSameCloud(cloud, fromLaz, 0.5 * step + floatResolution(fromLaz), colour);
    }
  }
}

// The shared .las twins' own records, encoded here, against LASzip's
// chunks in the .laz files (one chunk each): the same bytes, so a LASzip
// decoder reads what we write. simple (format 3, point10 items) and
// 1_4_w_evlr (format 6, layered point14 items).
TEST(LazWriting, EncodingTheTwinsRecordsGivesLaszipsChunkBytes) {
  for (const char* stem : {"simple", "1_4_w_evlr"}) {
    SCOPED_TRACE(stem);
    const std::string las = realLas((std::string(stem) + ".las").c_str());
    const std::string laz = realLas((std::string(stem) + ".laz").c_str());
    if (las.empty() || laz.empty()) GTEST_SKIP() << "shared LAS data not found";
    const io::laz::LazFile theirs = io::laz::openLazFile(laz);
    ASSERT_EQ(theirs.chunks.size(), 1u);
    const std::vector<std::uint8_t> lazBytes = readBytes(laz);
    const io::laz::Chunk& chunk = theirs.chunks.front();
    const std::vector<std::uint8_t> laszips(lazBytes.begin() + chunk.offset,
                                            lazBytes.begin() + chunk.offset + chunk.bytes);
    const std::vector<std::uint8_t> b = readBytes(las);
    std::uint32_t at = 0;
    std::memcpy(&at, b.data() + 96, 4);
    std::vector<std::uint8_t> ours;
    io::laz::encodeChunk(theirs.laszip.items, b.data() + at,
                         static_cast<std::uint32_t>(chunk.points), ours);
    EXPECT_EQ(ours.size(), laszips.size());
    EXPECT_TRUE(ours == laszips);
  }
}

// Several chunks, the last one short: the table's counts, and the same
// bytes from one thread and from four.
TEST(LazWriting, ChunksEncodedInParallelGiveTheBytesOfOneThread) {
  const PointCloud cloud = makeBuiltin("dense:120k");
  LasWriteOptions one, four;
  one.threads = 1;
  four.threads = 4;
  writePointCloudLas(scratch("one.laz"), cloud, one);
  writePointCloudLas(scratch("four.laz"), cloud, four);
  EXPECT_TRUE(readBytes(scratch("one.laz")) == readBytes(scratch("four.laz")));
  const io::laz::LazFile file = io::laz::openLazFile(scratch("four.laz"));
  ASSERT_EQ(file.chunks.size(), 3u);
  EXPECT_EQ(file.chunks[0].points, 50000u);
  EXPECT_EQ(file.chunks[1].points, 50000u);
  EXPECT_EQ(file.chunks[2].points, 20000u);
  expectSameCloud(cloud, loadQuiet(scratch("four.laz")),
                  0.5 * io::chooseLasQuantization(cloud).scale.x + floatResolution(cloud),
                  cloud.hasColor());
}

// No points: a header, the laszip VLR and an empty chunk table, which the
// reader opens.
TEST(LazWriting, EmptyCloudGivesAnEmptyTable) {
  const PointCloud empty;
  writePointCloudLas(scratch("empty.laz"), empty);
  const io::laz::LazFile file = io::laz::openLazFile(scratch("empty.laz"));
  EXPECT_EQ(file.las.info.headerPoints, 0u);
  EXPECT_TRUE(file.chunks.empty());
}

// Our laszip VLR against LASzip's in simple.laz (format 3): compressor,
// coder, chunk size and items.
TEST(LazWriting, LaszipVlrIsLaszipsForTheFormat) {
  const std::string simple = realLas("simple.laz");
  if (simple.empty()) GTEST_SKIP() << "shared LAS data not found";
  const io::laz::LazFile theirs = io::laz::openLazFile(simple);
  const std::vector<std::uint8_t> vlr =
      io::laz::laszipVlr(io::laz::itemsForPointFormat(3), io::laz::kDefaultChunkPoints);
  const io::laz::LaszipVlr ours = io::laz::parseLaszipVlr("ours", vlr.data() + 54, vlr.size() - 54);
  EXPECT_EQ(ours.compressor, theirs.laszip.compressor);
  EXPECT_EQ(ours.coder, theirs.laszip.coder);
  EXPECT_EQ(ours.chunkSize, theirs.laszip.chunkSize);
  ASSERT_EQ(ours.items.size(), theirs.laszip.items.size());
  for (std::size_t i = 0; i < ours.items.size(); ++i) {
    EXPECT_EQ(ours.items[i].type, theirs.laszip.items[i].type);
    EXPECT_EQ(ours.items[i].size, theirs.laszip.items[i].size);
    EXPECT_EQ(ours.items[i].version, theirs.laszip.items[i].version);
  }
  EXPECT_EQ(io::laz::itemsForPointFormat(6).front().type, io::laz::ItemType::Point14);
  EXPECT_EQ(io::laz::itemsForPointFormat(7).back().type, io::laz::ItemType::Rgb14);
  // Every format's items make its record, and extra bytes one item more.
  for (int format = 0; format <= 10; ++format) {
    EXPECT_EQ(io::laz::recordLength(io::laz::itemsForPointFormat(format)),
              io::lasRecordLayout(format).size)
        << format;
    EXPECT_EQ(io::laz::recordLength(io::laz::itemsForPointFormat(format, 5)),
              io::lasRecordLayout(format).size + 5u)
        << format;
  }
}

// A built-in scene through convert: to LAZ, then on to PLY; the PLY holds
// the scene within half a step, its colours, its intensities mapped.
TEST(LazWritingCli, ConvertToLazAndOnToPly) {
  const std::string laz = scratch("scene.laz"), ply = scratch("scene.ply");
  fs::remove(laz);
  test::ProcessResult r = test::runProcess({PBPR_BATCH_EXE, "convert", "builtin:scene", "-o", laz});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("LAZ"), std::string::npos) << r.err;
  r = test::runProcess({PBPR_BATCH_EXE, "convert", laz, "-o", ply});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const PointCloud scene = makeBuiltin("scene"), back = loadQuiet(ply);
  ASSERT_EQ(back.size(), scene.size());
  const double step = io::chooseLasQuantization(scene).scale.x;
  double worst = 0.0;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const glm::dvec3 d = glm::abs(back.world(i) - scene.world(i));
    worst = std::max({worst, d.x, d.y, d.z});
  }
  EXPECT_LE(worst, 0.5 * step + floatResolution(back));
  EXPECT_TRUE(back.colors == scene.colors);
  // The scene's intensities are not LAS's whole numbers: they span 0..65535.
  const double gain = io::planLasRecords(scene, 3, {}).intensityScale;
  ASSERT_EQ(back.intensities.size(), scene.size());
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const double want = std::min(65535.0, std::round(std::max(0.0f, scene.intensities[i]) * gain));
    ASSERT_EQ(back.intensities[i], static_cast<float>(want)) << "point " << i;
  }
}
