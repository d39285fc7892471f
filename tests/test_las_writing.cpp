// Writing LAS (writePointCloudLas, las_writer.h): every shared LAS file and
// the built-in clouds written and read back attribute for attribute, a LAS
// input's integers kept when its scale is, the quantization rule's bound
// (half a step), the header's counts and bounds against the records, the
// choice of point format and its refusals, intensities of other ranges, and
// that a failed write leaves no file behind; `pbpr-batch convert` to .las
// with its usage errors.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/point_cloud.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "image_compare.h"
#include "io/formats/las/las_writer.h"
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
  return (fs::path(test::scratchDir("las_writing")) / name).string();
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <typename T>
T at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

// The record integers X Y Z of every point of an uncompressed LAS file.
std::vector<glm::ivec3> recordIntegers(const std::string& path) {
  const std::string b = readAll(path);
  const auto offset = at<std::uint32_t>(b, 96);
  const auto length = at<std::uint16_t>(b, 105);
  const std::uint64_t count = b[25] >= 4 ? at<std::uint64_t>(b, 247) : at<std::uint32_t>(b, 107);
  std::vector<glm::ivec3> xyz(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::size_t r = offset + i * length;
    xyz[i] = {at<std::int32_t>(b, r), at<std::int32_t>(b, r + 4), at<std::int32_t>(b, r + 8)};
  }
  return xyz;
}

std::vector<std::string> temporaryFilesIn(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos)
      found.push_back(e.path().string());
  }
  return found;
}

}  // namespace

// Each shared file through the cloud, in its automatic format and in
// each written format that holds its classes: every attribute the cloud
// has comes back, positions within half the scale (plus the floats' own
// rounding).
TEST(LasWriting, SharedFilesComeBackAttributeForAttribute) {
  for (const char* name : {"simple.las", "autzen.las", "extrabytes.las", "simple1_4.las",
                           "test1_4.las", "1_4_w_evlr.las"}) {
    const std::string input = realLas(name);
    if (input.empty()) GTEST_SKIP() << "shared LAS data not found";
    const PointCloud cloud = loadQuiet(input);
    for (int format : {0, 1, 3, 6, 7}) {
      SCOPED_TRACE(std::string(name) + " format " + std::to_string(format));
      const std::string out = scratch(std::string("rt-") + std::to_string(format) + "-" + name);
      try {
        writePointCloudLas(out, cloud, {format});
      } catch (const Error& e) {
        // Only formats 1 and 3 refuse, for classes above 31 (simple1_4.las).
        EXPECT_LT(format, 6) << e.what();
        EXPECT_NE(std::string(e.what()).find("class"), std::string::npos) << e.what();
        continue;
      }
      const PointCloud back = loadQuiet(out);
      // Half a step of quantization, then the floats' rounding of what is read.
      const io::LasQuantization q = io::chooseLasQuantization(cloud);
      expectSameCloud(cloud, back, 0.5 * q.scale.x + floatResolution(back),
                      format == 3 || format == 7 || (format == 0 && cloud.hasColor()));
    }
  }
}

// A LAS input's scale and offset, kept: the records' integers are the input's.
TEST(LasWriting, KeptScaleGivesBackTheInputsIntegers) {
  const std::string input = realLas("simple.las");
  if (input.empty()) GTEST_SKIP() << "shared LAS data not found";
  const PointCloud cloud = loadQuiet(input);
  LasWriteOptions options;
  options.keepQuantization = true;
  options.scale = glm::dvec3(0.01);
  options.offset = glm::dvec3(0.0);
  const std::string out = scratch("kept-simple.las");
  writePointCloudLas(out, cloud, options);
  EXPECT_EQ(recordIntegers(out), recordIntegers(input));
  // A scale finer than the cloud's floats can hold is not kept.
  options.scale = glm::dvec3(1e-7);
  writePointCloudLas(out, cloud, options);
  const std::string b = readAll(out);
  EXPECT_EQ(at<double>(b, 131), io::chooseLasQuantization(cloud).scale.x);
}

// The rule: the smallest power of ten not below the floats' resolution,
// the offset a whole unit under the minimum, every point within half a step.
TEST(LasWriting, QuantizationKeepsEveryPointWithinHalfAStep) {
  PointCloud geo = makeSphere();
  geo.origin = {500000.25, 4000000.5, 120.0};
  PointCloud wide = makeSphere();
  for (glm::vec3& p : wide.positions) p *= 3.0e5f;  // 600 km across: coarser than a millimetre
  for (const PointCloud* cloud : {&geo, &wide}) {
    const io::LasQuantization q = io::chooseLasQuantization(*cloud);
    SCOPED_TRACE(q.scale.x);
    const glm::dvec3 lo = cloud->origin + glm::dvec3(cloud->bounds().min);
    EXPECT_EQ(q.offset, glm::floor(lo));
    const double exponent = std::log10(q.scale.x);
    EXPECT_NEAR(exponent, std::round(exponent), 1e-9);
    EXPECT_GE(q.scale.x, floatResolution(*cloud));
    EXPECT_LT(q.scale.x / 10.0, floatResolution(*cloud));
    const std::string out = scratch("quantized.las");
    writePointCloudLas(out, *cloud);
    const PointCloud back = loadQuiet(out);
    ASSERT_EQ(back.size(), cloud->size());
    double worst = 0.0;
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      const glm::dvec3 d = glm::abs(back.world(i) - cloud->world(i));
      worst = std::max({worst, d.x, d.y, d.z});
    }
    EXPECT_LE(worst, 0.5 * q.scale.x + floatResolution(back));
  }
  EXPECT_DOUBLE_EQ(io::chooseLasQuantization(wide).scale.x, 0.1);  // floats 0.03 apart at 3e5
}

// The header against the records: counts by return, bounds from the
// integers, the version and the point format byte.
TEST(LasWriting, HeaderAgreesWithTheRecords) {
  PointCloud cloud = makeSphere();
  cloud.returnNumbers.assign(cloud.size(), 1);
  for (std::size_t i = 0; i < cloud.size(); i += 3) cloud.returnNumbers[i] = 2;
  const std::size_t seconds = (cloud.size() + 2) / 3;
  for (int format : {1, 6}) {
    const std::string out = scratch("header-" + std::to_string(format) + ".las");
    writePointCloudLas(out, cloud, {format});
    const std::string b = readAll(out);
    SCOPED_TRACE(format);
    EXPECT_EQ(b[24], 1);
    EXPECT_EQ(b[25], format >= 6 ? 4 : 2);
    EXPECT_EQ(static_cast<int>(static_cast<unsigned char>(b[104])), format);
    EXPECT_EQ(at<std::uint16_t>(b, 94), format >= 6 ? 375 : 227);
    if (format >= 6) {
      EXPECT_EQ(at<std::uint32_t>(b, 107), 0u);  // legacy count left 0 for formats 6-10
      EXPECT_EQ(at<std::uint64_t>(b, 247), cloud.size());
      EXPECT_EQ(at<std::uint64_t>(b, 255), cloud.size() - seconds);
      EXPECT_EQ(at<std::uint64_t>(b, 263), seconds);
      EXPECT_EQ(at<std::uint16_t>(b, 6) & 0x10, 0x10);  // WKT bit, as 1.4 asks of 6-10
    } else {
      EXPECT_EQ(at<std::uint32_t>(b, 107), cloud.size());
      EXPECT_EQ(at<std::uint32_t>(b, 111), cloud.size() - seconds);
      EXPECT_EQ(at<std::uint32_t>(b, 115), seconds);
    }
    const std::vector<glm::ivec3> xyz = recordIntegers(out);
    glm::ivec3 lo = xyz.front(), hi = xyz.front();
    for (const glm::ivec3& p : xyz) lo = glm::min(lo, p), hi = glm::max(hi, p);
    for (int k = 0; k < 3; ++k) {
      const double scale = at<double>(b, 131 + 8 * k), offset = at<double>(b, 155 + 8 * k);
      EXPECT_EQ(at<double>(b, 179 + 16 * k), hi[k] * scale + offset);
      EXPECT_EQ(at<double>(b, 187 + 16 * k), lo[k] * scale + offset);
    }
    LoadReport report;
    LoadOptions options;
    options.computeSamplingInterval = false;
    options.strict = true;  // a header the records contradict would throw
    EXPECT_NO_THROW(loadInputs({out}, options, &report));
  }
}

// Records packed from an index list are those of the range, picked.
TEST(LasWriting, RecordsOfAnIndexListAreTheRangesPicked) {
  const PointCloud cloud = makeBuiltin("scene");
  const io::LasRecordPlan plan = io::planLasRecords(cloud, 7, io::chooseLasQuantization(cloud));
  const std::size_t n = 1000, length = plan.recordLength;
  std::vector<std::uint8_t> all(n * length), picked(3 * length);
  const io::LasRecordStats whole = io::packLasRecords(cloud, plan, 0, n, all.data());
  const std::size_t indices[] = {917, 3, 400};
  const io::LasRecordStats some = io::packLasRecordsOf(cloud, plan, indices, 3, picked.data());
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(0, std::memcmp(picked.data() + k * length, all.data() + indices[k] * length, length))
        << k;
  }
  EXPECT_EQ(some.points, 3u);
  EXPECT_EQ(whole.points, n);
  EXPECT_TRUE(glm::all(glm::greaterThanEqual(some.min, whole.min)));
}

TEST(LasWriting, PointFormatFollowsTheCloud) {
  PointCloud cloud = makeSphere();
  const std::string path = "x.las";
  EXPECT_EQ(io::chooseLasPointFormat(path, cloud, 0), cloud.hasColor() ? 3 : 1);
  cloud.colors.clear();
  EXPECT_EQ(io::chooseLasPointFormat(path, cloud, 0), 1);
  cloud.classifications.assign(cloud.size(), 2);
  cloud.classifications[7] = 40;  // beyond the 5 bits of formats 0-5
  EXPECT_EQ(io::chooseLasPointFormat(path, cloud, 0), 6);
  EXPECT_EQ(io::chooseLasPointFormat(path, cloud, 6), 6);
  EXPECT_THROW(io::chooseLasPointFormat(path, cloud, 1), Error);
  cloud.classifications.clear();
  cloud.returnNumbers.assign(cloud.size(), 9);  // beyond 3 bits
  EXPECT_EQ(io::chooseLasPointFormat(path, cloud, 0), 6);
  for (int bad : {2, 4, 5, 8, 10, -1})
    EXPECT_THROW(io::chooseLasPointFormat(path, cloud, bad), UsageError) << bad;
}

// Values of 0..1 (PTX, text) span the uint16 range; LAS's whole values stay.
TEST(LasWriting, IntensitiesOfOtherRangesSpanUint16) {
  PointCloud cloud = makeSphere();
  cloud.intensities.assign(cloud.size(), 0.25f);
  cloud.intensities[0] = 1.0f;
  cloud.intensities[1] = 0.0f;
  const std::string out = scratch("unit-intensity.las");
  writePointCloudLas(out, cloud);
  const PointCloud back = loadQuiet(out);
  EXPECT_EQ(back.intensities[0], 65535.0f);
  EXPECT_EQ(back.intensities[1], 0.0f);
  EXPECT_EQ(back.intensities[2], std::round(0.25f * 65535.0f));
  cloud.intensities.assign(cloud.size(), 1200.0f);
  writePointCloudLas(out, cloud);
  EXPECT_EQ(loadQuiet(out).intensities[5], 1200.0f);
}

// A refusal leaves an existing file as it was and no temporary beside it.
TEST(LasWriting, FailedWriteLeavesNoFile) {
  const std::string dir = test::scratchDir("las_writing_fail");
  const std::string out = (fs::path(dir) / "kept.las").string();
  { std::ofstream(out) << "before"; }
  PointCloud cloud = makeSphere();
  cloud.classifications.assign(cloud.size(), 99);
  EXPECT_THROW(writePointCloudLas(out, cloud, {3}), Error);
  EXPECT_EQ(readAll(out), "before");
  EXPECT_THROW(writePointCloudLas(dir + "/no-such-folder/x.las", cloud), Error);
  EXPECT_THROW(writePointCloudLas(dir, cloud), Error);  // a folder
  EXPECT_THROW(writePointCloudLas(dir + "/x.copc.laz", cloud), UsageError);
  EXPECT_TRUE(temporaryFilesIn(dir).empty());
  writePointCloudLas(out, cloud, {6});
  EXPECT_EQ(loadQuiet(out).size(), cloud.size());
  EXPECT_TRUE(temporaryFilesIn(dir).empty());
}

TEST(LasWriting, FormatTableSaysLasAndLazAreWritten) {
  for (const FormatInfo& f : formats()) {
    if (f.name == "las" || f.name == "laz") {
      EXPECT_TRUE(f.writes) << f.name;
    }
  }
}

TEST(LasWritingCli, ConvertWritesLasAndRefusesWhatItCannot) {
  const std::string out = scratch("cli-sphere.las");
  fs::remove(out);
  const auto convert = [](std::vector<std::string> args) {
    args.insert(args.begin(), {PBPR_BATCH_EXE, "convert", "builtin:sphere"});
    return test::runProcess(args);
  };
  const test::ProcessResult ok = convert({"-o", out, "--point-format", "6"});
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_TRUE(ok.out.empty());
  EXPECT_NE(ok.err.find("LAS"), std::string::npos) << ok.err;
  EXPECT_EQ(static_cast<unsigned char>(readAll(out)[104]), 6);
  EXPECT_EQ(loadQuiet(out).size(), makeBuiltin("sphere").size());
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"-o", scratch("x.las"), "--point-format", "5"},
                                             {"-o", scratch("x.ply"), "--point-format", "6"},
                                             {"-o", scratch("x.e57")}}) {
    const test::ProcessResult r = convert(bad);
    EXPECT_EQ(r.exitCode, 2) << bad[1] << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
}
