#pragma once
// What the fast-reader tests (test_fast_ply.cpp, test_fast_pcd.cpp) share:
// PLY files written from properties and rows, and the loading of a file by
// the fast readers and by PCL's path, compared exactly.
#include <gtest/gtest.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace pbpr::test::readers {

/// Writes `bytes` to the scratch folder of these tests; returns the path.
std::string write(const std::string& name, const std::string& bytes);

// --- PLY writing ---------------------------------------------------------------

enum class Format { Ascii, LittleEndian, BigEndian };

struct Prop {
  std::string type;  ///< PLY spelling: float, double, uchar, ushort, short, int, ...
  std::string name;
};

template <typename T>
void appendValue(std::string& out, T v, bool bigEndian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof v);
  if (bigEndian) std::reverse(bytes, bytes + sizeof v);
  out.append(bytes, sizeof v);
}

/// Appends `v` as the PLY type `type`.
void appendBinary(std::string& out, const std::string& type, double v, bool bigEndian);

/// A PLY header of `count` vertices with `props`, then `moreElements`.
std::string plyHeader(Format format, const std::vector<Prop>& props, std::size_t count,
                      const std::string& moreElements = "");

/// A PLY file of `rows` (one value per property, in the properties' order).
std::string ply(Format format, const std::vector<Prop>& props,
                const std::vector<std::vector<double>>& rows, const std::string& moreElements = "",
                const std::string& moreData = "");

/// Points in -5..5 (and values for the other properties: colours 0..255,
/// intensities 0..1000), reproducibly.
std::vector<std::vector<double>> rowsFor(const std::vector<Prop>& props, std::size_t n,
                                         std::uint32_t seed = 1);

/// The index of property `name` in `props`.
std::size_t column(const std::vector<Prop>& props, const std::string& name);

/// "ascii", "le" or "be", for file names.
const char* formatName(Format f);

// --- loading -------------------------------------------------------------------

struct Loaded {
  PointCloud cloud;
  LoadReport report;
};

/// Loads `path` alone, by the fast readers where they take it or by PCL.
Loaded load(const std::string& path, bool fast);

/// The message of loading `path` with the fast readers on, "(no error)" if none.
std::string errorOf(const std::string& path);

/// Every per-point array, the origin and the scan's grid, exactly.
void expectSameCloud(const PointCloud& fast, const PointCloud& pcl);

/// Reads `path` both ways; the fast one must have been used, and agree.
Loaded expectFastEqualsPcl(const std::string& path);

}  // namespace pbpr::test::readers
