// The format table (pbpr::formats(), io/format_table.h): every file of the shared
// data through every reader its row offers, compared; a file whose
// extension lies read by its content; one name table for every reader.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "fast_readers_common.h"
#include "image_compare.h"

namespace pbpr {
namespace {

namespace fs = std::filesystem;
using test::readers::expectSameCloud;

struct Outcome {
  std::string reader;  ///< LoadOptions::reader
  bool read = false;
  std::string error;
  PointCloud cloud;
  LoadReport report;
};

Outcome loadWith(const std::string& path, const std::string& reader) {
  Outcome o;
  o.reader = reader;
  LoadOptions options;
  options.reader = reader;
  options.computeSamplingInterval = false;
  try {
    o.cloud = loadInputs({path}, options, &o.report);
    o.read = true;
  } catch (const Error& e) {
    o.error = e.what();
  }
  return o;
}

const FormatInfo* row(const std::string& name) {
  static const std::vector<FormatInfo> table = formats();
  for (const FormatInfo& f : table) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::vector<std::string> sharedDataFiles() {
  std::vector<std::string> files;
  std::error_code ec;
  if (!fs::is_directory(PBPR_TEST_DATA_DIR, ec)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(PBPR_TEST_DATA_DIR)) {
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The shared data's E57 files that no reader may take (e57/README.md): two
// damaged, two without points.
bool refusedE57(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  return name == "bad-crc.e57" || name == "InvalidCVHeader.e57" || name == "ZeroPoints.e57" ||
         name == "empty.e57";
}

// Whether the shared data's file is a point file the table must read: its
// extension's row reads, except the .txt files, which are licences, and
// the E57 files made to be refused.
bool mustBeRead(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext == ".txt" || refusedE57(path)) return false;
  for (const FormatInfo& f : formats()) {
    if (std::find(f.extensions.begin(), f.extensions.end(), ext) != f.extensions.end())
      return f.reads;
  }
  return false;
}

// "auto", then every reader name of the table: a row without the reader
// named reads as "auto" does, and a container (.conf) passes the choice on
// to its members. `format`: the row that takes `path`, or why none does.
std::vector<std::string> readersOf(const std::string& path, std::string& format) {
  try {
    format = formatOf(path);
  } catch (const Error& e) {
    format = std::string("(none: ") + e.what() + ")";
  }
  std::vector<std::string> readers{"auto"};
  for (const FormatInfo& f : formats()) {
    for (const std::string& r : f.readers) {
      if (std::find(readers.begin(), readers.end(), r) == readers.end()) readers.push_back(r);
    }
  }
  return readers;
}

TEST(Formats, EverySharedFileThroughEveryReaderYieldsTheSame) {
  const std::vector<std::string> files = sharedDataFiles();
  if (files.empty()) GTEST_SKIP() << "real data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  std::size_t read = 0, comparedPaths = 0, refused = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    std::string format;
    std::vector<Outcome> outcomes;
    for (const std::string& reader : readersOf(path, format)) {
      outcomes.push_back(loadWith(path, reader));
    }
    std::cout << path << " [" << format << "]\n";
    for (const Outcome& o : outcomes) {
      std::cout << "  " << o.reader << ": "
                << (o.read ? std::to_string(o.cloud.size()) + " points, read by " +
                                 o.report.inputs.at(0).reader
                           : "refused: " + o.error)
                << "\n";
    }
    const Outcome& automatic = outcomes.front();
    EXPECT_EQ(automatic.read, mustBeRead(path)) << automatic.error;
    if (!automatic.read) {
      ++refused;
      EXPECT_NE(automatic.error.find(path), std::string::npos) << "the message names the file";
      for (const Outcome& o : outcomes)
        EXPECT_FALSE(o.read) << o.reader << " reads what auto refuses";
      continue;
    }
    ++read;
    bool byAReaderOfItsRow = false;
    for (std::size_t k = 1; k < outcomes.size(); ++k) {
      const Outcome& o = outcomes[k];
      if (!o.read) {
        EXPECT_NE(o.error.find(path), std::string::npos) << o.error;
        continue;
      }
      SCOPED_TRACE("reader " + o.reader + " against auto");
      byAReaderOfItsRow =
          byAReaderOfItsRow || o.report.inputs.at(0).reader == automatic.report.inputs.at(0).reader;
      if (o.report.inputs.at(0).reader != automatic.report.inputs.at(0).reader) ++comparedPaths;
      expectSameCloud(o.cloud, automatic.cloud);
      EXPECT_EQ(o.report.inputs.at(0).metadata, automatic.report.inputs.at(0).metadata);
      EXPECT_EQ(o.report.inputs.at(0).droppedNonFinite,
                automatic.report.inputs.at(0).droppedNonFinite);
    }
    EXPECT_TRUE(byAReaderOfItsRow) << "auto read it by a reader its row does not name";
  }
  std::cout << files.size() << " files: " << read << " read, " << refused << " refused; "
            << comparedPaths << " comparisons of two different readers\n";
  EXPECT_GT(read, 0u);
  EXPECT_GT(comparedPaths, 0u) << "no file of the shared data was read by two readers";
}

// The E57 files made to be refused are E57 files by their content, and
// their errors name the file (tests/test_e57_points.cpp checks the rest of
// each message).
TEST(Formats, RefusedFilesSayWhatTheyAre) {
  const std::vector<std::string> files = sharedDataFiles();
  if (files.empty()) GTEST_SKIP() << "real data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  std::size_t refused = 0;
  for (const std::string& path : files) {
    if (!refusedE57(path)) continue;
    SCOPED_TRACE(path);
    EXPECT_EQ(formatOf(path), "e57");
    const Outcome o = loadWith(path, "auto");
    ASSERT_FALSE(o.read);
    EXPECT_NE(o.error.find(path), std::string::npos) << o.error;
    ++refused;
  }
  EXPECT_EQ(refused, 4u);
}

TEST(Formats, TheTableNamesEachExtensionOnce) {
  std::vector<std::string> seen;
  for (const FormatInfo& f : formats()) {
    EXPECT_FALSE(f.name.empty());
    EXPECT_FALSE(f.signature.empty()) << f.name;
    EXPECT_EQ(f.reads, !f.readers.empty()) << f.name;
    for (const std::string& e : f.extensions) {
      EXPECT_EQ(std::count(seen.begin(), seen.end(), e), 0) << e;
      seen.push_back(e);
    }
  }
  EXPECT_TRUE(row("ply")->writes);
  EXPECT_EQ(row("ply")->readers, (std::vector<std::string>{"pbpr", "pcl"}));
}

using test::readers::Format;
using test::readers::ply;
using test::readers::Prop;
using test::readers::rowsFor;

// This suite's own scratch folder: the fast_readers ctest case runs the
// same binary at the same time and clears its own.
std::string write(const std::string& name, const std::string& bytes) {
  return test::writeScratchFile("formats", name, bytes);
}

TEST(Formats, AFileWhoseExtensionLiesIsReadByItsContent) {
  const std::vector<Prop> props{{"float", "x"}, {"float", "y"}, {"float", "z"}};
  const std::string bytes = ply(Format::LittleEndian, props, rowsFor(props, 50));
  const std::string asXyz = write("lying.xyz", bytes);
  const std::string asUnknown = write("lying.dat", bytes);
  for (const std::string& path : {asXyz, asUnknown}) {
    SCOPED_TRACE(path);
    EXPECT_EQ(formatOf(path), "ply");
    const Outcome o = loadWith(path, "auto");
    ASSERT_TRUE(o.read) << o.error;
    EXPECT_EQ(o.cloud.size(), 50u);
    ASSERT_EQ(o.report.warnings.size(), 1u);
    EXPECT_NE(o.report.warnings[0].find("read as ply"), std::string::npos) << o.report.warnings[0];
  }
  // An E57 signature under a .ply name: read as E57 (a warning says so),
  // whose reader refuses the 48 bytes that follow, naming the file.
  const std::string e57 = write("really.ply", std::string("ASTM-E57") + std::string(40, '\0'));
  const Outcome o = loadWith(e57, "auto");
  ASSERT_FALSE(o.read);
  EXPECT_NE(o.error.find(e57), std::string::npos) << o.error;
  EXPECT_NE(o.error.find("E57"), std::string::npos) << o.error;
  // Unknown extension and content: refused, with the known extensions.
  const Outcome junk = loadWith(write("junk.dat", "nothing a reader knows\n"), "auto");
  ASSERT_FALSE(junk.read);
  EXPECT_NE(junk.error.find("unknown point file type '.dat'"), std::string::npos) << junk.error;
  EXPECT_NE(junk.error.find(".ply .pcd .las"), std::string::npos) << junk.error;
}

TEST(Formats, AnUnknownReaderIsAUsageError) {
  const std::vector<Prop> props{{"float", "x"}, {"float", "y"}, {"float", "z"}};
  const std::string path = write("reader_choice.ply", ply(Format::Ascii, props, rowsFor(props, 5)));
  LoadOptions options;
  options.reader = "fastest";
  EXPECT_THROW(loadInputs({path}, options), UsageError);
}

// Each alias of attribute_names.h, in a file both readers take: the same
// attributes and values from libpbpr's reader and PCL's.
TEST(Formats, EveryAttributeNameYieldsTheSameOnEveryReader) {
  const std::vector<std::vector<Prop>> layouts = {
      {{"float", "x"}, {"float", "y"}, {"float", "z"}, {"float", "scalar_intensity"}},
      {{"float", "x"},
       {"float", "y"},
       {"float", "z"},
       {"uchar", "r"},
       {"uchar", "g"},
       {"uchar", "b"}},
      {{"float", "x"},
       {"float", "y"},
       {"float", "z"},
       {"uchar", "diffuse_red"},
       {"uchar", "diffuse_green"},
       {"uchar", "diffuse_blue"}},
      {{"float", "x"},
       {"float", "y"},
       {"float", "z"},
       {"float", "normal_x"},
       {"float", "normal_y"},
       {"float", "normal_z"}},
      {{"float", "x"},
       {"float", "y"},
       {"float", "z"},
       {"float", "nx"},
       {"float", "ny"},
       {"float", "nz"},
       {"float", "intensity"}},
  };
  int k = 0;
  for (const std::vector<Prop>& props : layouts) {
    const std::string path = write("names_" + std::to_string(k++) + ".ply",
                                   ply(Format::LittleEndian, props, rowsFor(props, 40)));
    SCOPED_TRACE(path + " (" + props[3].name + ")");
    const Outcome own = loadWith(path, "pbpr");
    const Outcome pcl = loadWith(path, "pcl");
    ASSERT_TRUE(own.read) << own.error;
    ASSERT_TRUE(pcl.read) << pcl.error;
    EXPECT_TRUE(own.cloud.hasIntensity() || own.cloud.hasColor() || own.cloud.hasNormals())
        << "the alias was not taken";
    expectSameCloud(own.cloud, pcl.cloud);
  }
}

}  // namespace
}  // namespace pbpr
