// The LAZ reader: the shared .laz files against their .las twins field by
// field and record by record, every point format written here as LAS and
// compressed (fixed and variable chunks, the chunk table's offset at the
// end, extra bytes, point10 v1 items), a .conf's LAZ scan, chunks decoded in parallel in file
// order. Damaged files are test_laz_damaged.cpp's.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "image_compare.h"
#include "io/formats/laz/laz_chunk_reader.h"
#include "io/formats/laz/laz_file.h"
#include "las_writer.h"
#include "laz_bytes.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  return test::writeScratchFile("laz_reader", name, bytes);
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string shared(const std::string& name) {
  const std::string dir = test::dataDir();
  if (dir.empty()) return "";
  const std::string path = dir + "/las/" + name;
  return fs::exists(path) ? path : "";
}

#define SHARED_OR_SKIP(var, name)       \
  const std::string var = shared(name); \
  if (var.empty()) GTEST_SKIP() << name << " not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR << ")"

PointCloud load(const std::string& path, LoadReport* report = nullptr) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  return loadInputs({path}, options, report);
}

// Every field the LAS reader gives, point by point.
void expectSameClouds(const PointCloud& laz, const PointCloud& las) {
  ASSERT_EQ(laz.size(), las.size());
  EXPECT_EQ(laz.origin, las.origin);
  EXPECT_EQ(laz.hasColor(), las.hasColor());
  EXPECT_EQ(laz.hasGpsTime(), las.hasGpsTime());
  ASSERT_EQ(laz.colors.size(), las.colors.size());
  ASSERT_EQ(laz.intensities.size(), las.intensities.size());
  ASSERT_EQ(laz.classifications.size(), las.classifications.size());
  ASSERT_EQ(laz.returnNumbers.size(), las.returnNumbers.size());
  ASSERT_EQ(laz.gpsTimes.size(), las.gpsTimes.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < laz.size(); ++i) {
    const bool same = laz.positions[i] == las.positions[i] &&
                      (laz.colors.empty() || laz.colors[i] == las.colors[i]) &&
                      laz.intensities[i] == las.intensities[i] &&
                      laz.classifications[i] == las.classifications[i] &&
                      laz.returnNumbers[i] == las.returnNumbers[i] &&
                      (laz.gpsTimes.empty() || laz.gpsTimes[i] == las.gpsTimes[i]);
    if (!same && differing++ < 5) ADD_FAILURE() << "point " << i << " differs";
  }
  EXPECT_EQ(differing, 0u);
}

// The records every chunk decodes to, nothing skipped, against the .las's.
void expectSameRecords(const std::string& lazPath, const std::string& lasBytes, unsigned threads) {
  const io::laz::LazFile f = io::laz::openLazFile(lazPath);
  const std::size_t stride = static_cast<std::size_t>(f.las.info.recordLength);
  const auto lasDataOffset = [&] {
    std::uint32_t offset = 0;
    std::memcpy(&offset, lasBytes.data() + 96, 4);
    return static_cast<std::size_t>(offset);
  }();
  ASSERT_EQ(lasBytes.size() >= lasDataOffset + f.las.info.headerPoints * stride, true);
  io::laz::ChunkReader reader(f, {}, threads);
  std::size_t differing = 0;
  for (std::size_t k = 0; k < f.chunks.size(); ++k) {
    const std::uint8_t* records = reader.records(k);
    const std::size_t first = static_cast<std::size_t>(f.chunks[k].firstPoint);
    for (std::size_t i = 0; i < f.chunks[k].points; ++i) {
      const char* expected = lasBytes.data() + lasDataOffset + (first + i) * stride;
      if (std::memcmp(records + i * stride, expected, stride) != 0 && differing++ < 5)
        ADD_FAILURE() << "record " << first + i << " (chunk " << k << ") differs";
    }
  }
  EXPECT_EQ(differing, 0u);
}

// Points on a tilted plane with every attribute varying, reproducibly.
std::vector<test::LasPoint> knownPoints(std::size_t n) {
  std::vector<test::LasPoint> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    test::LasPoint& p = out[i];
    const double u = static_cast<double>(i % 97), v = static_cast<double>(i / 97);
    p.xyz = glm::dvec3(1000.0 + 0.25 * u, 2000.0 + 0.125 * v, 0.01 * u + 0.02 * v);
    p.intensity = static_cast<std::uint16_t>(i * 37 % 65536);
    p.returnNumber = static_cast<std::uint8_t>(1 + i % 5);
    p.numberOfReturns = 5;
    p.classification = static_cast<std::uint8_t>(i % 19);
    p.gpsTime = 1000.0 + 0.001 * static_cast<double>(i);
    p.rgb = glm::u16vec3(static_cast<std::uint16_t>(i * 257 % 65536), 65535,
                         static_cast<std::uint16_t>(i % 300));
  }
  return out;
}

// A LAS file of `points` known points and its LAZ twin, both written.
struct Twin {
  std::string las, laz;
  std::string lasBytes;
};

Twin writeTwin(const std::string& name, const test::LasSpec& spec, std::size_t points,
               const test::LazSpec& laz) {
  Twin t;
  t.lasBytes = test::lasBytes(spec, knownPoints(points));
  t.las = write(name + ".las", t.lasBytes);
  t.laz = write(name + ".laz", test::lazFromLas(t.lasBytes, laz));
  return t;
}

}  // namespace

TEST(Laz, TheSharedFilesEqualTheirLasTwinsFieldByField) {
  SHARED_OR_SKIP(simple, "simple.laz");
  for (const char* name : {"simple", "1_4_w_evlr"}) {
    SCOPED_TRACE(name);
    const std::string laz = shared(std::string(name) + ".laz");
    const std::string las = shared(std::string(name) + ".las");
    ASSERT_FALSE(las.empty());
    LoadReport report;
    const PointCloud fromLaz = load(laz, &report);
    EXPECT_GT(fromLaz.size(), 0u);
    expectSameClouds(fromLaz, load(las));
    EXPECT_EQ(report.inputs.at(0).reader.rfind("LAZ ", 0), 0u) << report.inputs.at(0).reader;
    EXPECT_EQ(report.inputs.at(0).metadata.count("laz.items"), 1u);
    // Every record's bytes, with nothing skipped, are the .las file's.
    expectSameRecords(laz, readAll(las), 1);
    expectSameRecords(laz, readAll(las), 3);
  }
}

TEST(Laz, ALazFileNamedLasIsReadAsLazWithAWarning) {
  SHARED_OR_SKIP(simple, "simple.laz");
  const std::string renamed = write("simple_named.las", readAll(simple));
  LoadReport report;
  expectSameClouds(load(renamed, &report), load(shared("simple.las")));
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.warnings[0].find("read as laz"), std::string::npos) << report.warnings[0];
  // And a .copc.laz is LAZ, read whole.
  expectSameClouds(load(write("evlr.copc.laz", readAll(shared("1_4_w_evlr.laz")))),
                   load(shared("1_4_w_evlr.las")));
}

TEST(Laz, EveryPointFormatReadsAsItsLasTwin) {
  for (int format = 0; format <= 10; ++format) {
    // Formats 4, 5, 9 and 10 carry wave packet descriptors: the items
    // decode, the cloud does not keep them.
    for (const int extra : {0, 3}) {
      SCOPED_TRACE("format " + std::to_string(format) + ", " + std::to_string(extra) +
                   " extra bytes");
      test::LasSpec spec;
      spec.versionMinor = format >= 6 ? 4 : 2;
      spec.pointFormat = format;
      spec.extraBytes = extra;
      test::LazSpec laz;
      laz.chunkSize = 300;  // several chunks, the last one short
      const Twin t = writeTwin("format" + std::to_string(format) + "_" + std::to_string(extra),
                               spec, 1000, laz);
      expectSameClouds(load(t.laz), load(t.las));
      expectSameRecords(t.laz, t.lasBytes, 2);
    }
  }
}

TEST(Laz, VariableChunksAndTheTableOffsetAtTheEnd) {
  test::LasSpec spec;
  spec.pointFormat = 3;
  test::LazSpec variable;
  variable.chunkSize = 0xFFFFFFFFu;
  variable.variableChunks = {1, 500, 37, 462};
  const Twin v = writeTwin("variable", spec, 1000, variable);
  expectSameClouds(load(v.laz), load(v.las));
  EXPECT_EQ(io::laz::openLazFile(v.laz).chunks.size(), 4u);

  test::LazSpec atEnd;
  atEnd.chunkSize = 128;
  atEnd.tableOffsetAtEnd = true;
  spec.versionMinor = 4;
  spec.pointFormat = 7;
  spec.evlrs = 2;  // the EVLRs between the chunk table and the offset
  const Twin e = writeTwin("table_at_end", spec, 1000, atEnd);
  expectSameClouds(load(e.laz), load(e.las));
  EXPECT_EQ(io::laz::openLazFile(e.laz).chunks.size(), 8u);
  LoadReport report;
  load(e.laz, &report);
  EXPECT_EQ(report.inputs.at(0).metadata.at("las.evlrs"), "2");
}

TEST(Laz, Point10Version1Items) {
  test::LasSpec spec;
  test::LazSpec v1;
  v1.point10Version = 1;
  v1.chunkSize = 400;
  for (const int format : {1, 3}) {
    SCOPED_TRACE(format);
    spec.pointFormat = format;
    spec.extraBytes = format == 3 ? 2 : 0;
    const Twin t = writeTwin("point10_v1_" + std::to_string(format), spec, 1000, v1);
    expectSameClouds(load(t.laz), load(t.las));
    expectSameRecords(t.laz, t.lasBytes, 2);
    EXPECT_NE(io::laz::itemsText(io::laz::openLazFile(t.laz).laszip.items).find("point10 v1"),
              std::string::npos);
  }
}

// Early LASzip's pointwise compressor: one stream from the point data's
// start, no chunk table. Made of a one-chunk file: the table's offset and
// the table cut off, the compressor set to 1.
TEST(Laz, APointwiseFileIsOneStream) {
  test::LasSpec spec;
  spec.pointFormat = 1;
  const Twin t = writeTwin("chunked_once", spec, 700, {});
  std::string laz = readAll(t.laz);
  const test::LazPlaces p = test::lazPlaces(laz);
  laz = laz.substr(0, p.pointData) + laz.substr(p.pointData + 8, p.chunkTable - p.pointData - 8);
  const std::uint16_t pointwise = 1;
  std::memcpy(&laz[p.laszipVlr], &pointwise, 2);
  const std::string path = write("pointwise.laz", laz);
  LoadReport report;
  expectSameClouds(load(path, &report), load(t.las));
  EXPECT_EQ(report.inputs.at(0).metadata.at("laz.compressor"), "pointwise");
  EXPECT_EQ(report.inputs.at(0).metadata.at("laz.chunks"), "1");
}

TEST(Laz, AConfPlacesALazScan) {
  test::LasSpec spec;
  spec.pointFormat = 3;
  test::LazSpec laz;
  laz.chunkSize = 64;
  const Twin t = writeTwin("placed", spec, 200, laz);
  const std::string conf = write("placed.conf", "bmesh placed.laz 10 0 0 0 0 0 1\n");
  const std::string lasConf = write("placed_las.conf", "bmesh placed.las 10 0 0 0 0 0 1\n");
  expectSameClouds(load(conf), load(lasConf));
}

TEST(Laz, ChunksDecodeInParallelInFileOrder) {
  test::LasSpec spec;
  spec.pointFormat = 3;
  test::LazSpec laz;
  laz.chunkSize = 50;  // 60 chunks
  const Twin t = writeTwin("many_chunks", spec, 3000, laz);
  for (unsigned threads : {1u, 2u, 7u}) {
    SCOPED_TRACE(threads);
    expectSameRecords(t.laz, t.lasBytes, threads);
  }
  // A reader dropped half-way stops its threads.
  const io::laz::LazFile f = io::laz::openLazFile(t.laz);
  io::laz::ChunkReader reader(f, {}, 4);
  EXPECT_NE(reader.records(0), nullptr);
}

TEST(Laz, InfoFactsNameTheContainer) {
  SHARED_OR_SKIP(simple, "simple.laz");
  LoadReport report;
  load(simple, &report);
  const auto& m = report.inputs.at(0).metadata;
  EXPECT_EQ(m.at("laz.compressor"), "pointwise chunked");
  EXPECT_EQ(m.at("laz.chunk_size"), "50000");
  EXPECT_EQ(m.at("laz.chunks"), "1");
  EXPECT_EQ(m.at("laz.items"), "point10 v2 (20 bytes), gpstime11 v2 (8 bytes), rgb12 v2 (6 bytes)");
  EXPECT_EQ(m.at("las.point_format"), "3");
  load(shared("1_4_w_evlr.laz"), &report);
  EXPECT_EQ(report.inputs.at(0).metadata.at("laz.compressor"), "layered chunked");
  EXPECT_EQ(report.inputs.at(0).metadata.at("laz.items"), "point14 v3 (30 bytes)");
}
