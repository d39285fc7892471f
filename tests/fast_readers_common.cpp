// The fast-reader tests' shared helpers (fast_readers_common.h).
#include "fast_readers_common.h"

#include <pbpr/error.h>

#include <random>
#include <sstream>

#include "image_compare.h"

namespace pbpr::test::readers {

std::string write(const std::string& name, const std::string& bytes) {
  return writeScratchFile("fast_readers", name, bytes);
}

void appendBinary(std::string& out, const std::string& type, double v, bool bigEndian) {
  if (type == "float") return appendValue(out, static_cast<float>(v), bigEndian);
  if (type == "double") return appendValue(out, v, bigEndian);
  if (type == "uchar") return appendValue(out, static_cast<std::uint8_t>(v), bigEndian);
  if (type == "char") return appendValue(out, static_cast<std::int8_t>(v), bigEndian);
  if (type == "ushort") return appendValue(out, static_cast<std::uint16_t>(v), bigEndian);
  if (type == "short") return appendValue(out, static_cast<std::int16_t>(v), bigEndian);
  if (type == "uint") return appendValue(out, static_cast<std::uint32_t>(v), bigEndian);
  if (type == "int") return appendValue(out, static_cast<std::int32_t>(v), bigEndian);
  ADD_FAILURE() << "no writer for type " << type;
}

std::string plyHeader(Format format, const std::vector<Prop>& props, std::size_t count,
                      const std::string& moreElements) {
  std::ostringstream h;
  h << "ply\nformat "
    << (format == Format::Ascii          ? "ascii"
        : format == Format::LittleEndian ? "binary_little_endian"
                                         : "binary_big_endian")
    << " 1.0\ncomment written by test_fast_readers\nelement vertex " << count << "\n";
  for (const Prop& p : props) h << "property " << p.type << " " << p.name << "\n";
  h << moreElements << "end_header\n";
  return h.str();
}

std::string ply(Format format, const std::vector<Prop>& props,
                const std::vector<std::vector<double>>& rows, const std::string& moreElements,
                const std::string& moreData) {
  std::string out = plyHeader(format, props, rows.size(), moreElements);
  for (const auto& row : rows) {
    if (format == Format::Ascii) {
      std::ostringstream line;
      for (std::size_t k = 0; k < props.size(); ++k) {
        line.precision(props[k].type == "double" ? 17 : 9);
        line << (k ? " " : "") << row[k];
      }
      out += line.str() + "\n";
    } else {
      for (std::size_t k = 0; k < props.size(); ++k)
        appendBinary(out, props[k].type, row[k], format == Format::BigEndian);
    }
  }
  return out + moreData;
}

std::vector<std::vector<double>> rowsFor(const std::vector<Prop>& props, std::size_t n,
                                         std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> rows(n);
  for (auto& row : rows) {
    for (const Prop& p : props) {
      if (p.type == "float" || p.type == "double") {
        const double v =
            p.name == "x" || p.name == "y" || p.name == "z" ? coord(rng) : unit(rng) * 1000.0;
        // A float property holds a float: written as text it reads back exactly.
        row.push_back(p.type == "float" ? double(float(v)) : v);
      } else if (p.type == "ushort") {
        row.push_back(byte(rng) * 257.0);
      } else {
        row.push_back(byte(rng) % (p.type == "char" ? 128 : 256));
      }
    }
  }
  return rows;
}

std::size_t column(const std::vector<Prop>& props, const std::string& name) {
  for (std::size_t k = 0; k < props.size(); ++k)
    if (props[k].name == name) return k;
  ADD_FAILURE() << "no property " << name;
  return 0;
}

Loaded load(const std::string& path, bool fast) {
  LoadOptions o;
  o.reader = fast ? "auto" : "pcl";
  o.computeSamplingInterval = false;
  Loaded l;
  l.cloud = loadInputs({path}, o, &l.report);
  return l;
}

std::string errorOf(const std::string& path) {
  try {
    load(path, true);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void expectSameCloud(const PointCloud& fast, const PointCloud& pcl) {
  ASSERT_EQ(fast.size(), pcl.size());
  EXPECT_EQ(fast.origin, pcl.origin);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    if (fast.positions[i] != pcl.positions[i] && differing++ == 0) {
      ADD_FAILURE() << "point " << i << ": fast (" << fast.positions[i].x << ", "
                    << fast.positions[i].y << ", " << fast.positions[i].z << "), PCL ("
                    << pcl.positions[i].x << ", " << pcl.positions[i].y << ", "
                    << pcl.positions[i].z << ")";
    }
  }
  EXPECT_EQ(differing, 0u) << "positions differ";
  EXPECT_EQ(fast.colors, pcl.colors);
  EXPECT_EQ(fast.intensities, pcl.intensities);
  EXPECT_EQ(fast.normals, pcl.normals);
  EXPECT_EQ(fast.gridRows, pcl.gridRows);
  EXPECT_EQ(fast.gridCols, pcl.gridCols);
  EXPECT_EQ(fast.classifications, pcl.classifications);
  EXPECT_EQ(fast.returnNumbers, pcl.returnNumbers);
  EXPECT_EQ(fast.gpsTimes, pcl.gpsTimes);
  EXPECT_EQ(fast.opacities, pcl.opacities);
  EXPECT_EQ(fast.splatScales, pcl.splatScales);
  EXPECT_EQ(fast.splatRotations, pcl.splatRotations);
  ASSERT_EQ(fast.scans.size(), pcl.scans.size());
  EXPECT_EQ(fast.scans[0].gridWidth, pcl.scans[0].gridWidth);
  EXPECT_EQ(fast.scans[0].gridHeight, pcl.scans[0].gridHeight);
  EXPECT_EQ(fast.scans[0].points, pcl.scans[0].points);
}

Loaded expectFastEqualsPcl(const std::string& path) {
  Loaded fast = load(path, true);
  const Loaded pcl = load(path, false);
  EXPECT_NE(fast.report.inputs.at(0).reader.find("fast"), std::string::npos)
      << path << " was read by " << fast.report.inputs.at(0).reader;
  EXPECT_NE(pcl.report.inputs.at(0).reader.find("PCL"), std::string::npos);
  EXPECT_EQ(fast.report.inputs.at(0).droppedNonFinite, pcl.report.inputs.at(0).droppedNonFinite);
  expectSameCloud(fast.cloud, pcl.cloud);
  return fast;
}

const char* formatName(Format f) {
  return f == Format::Ascii ? "ascii" : f == Format::LittleEndian ? "le" : "be";
}

}  // namespace pbpr::test::readers
