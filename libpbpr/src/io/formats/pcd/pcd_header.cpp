#include "io/formats/pcd/pcd_header.h"

#include <pbpr/error.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "io/body_checks.h"
#include "io/utf8_bom.h"

namespace pbpr::io {
namespace {

[[noreturn]] void failPcd(const std::string& path, const std::string& why) {
  throw Error(path + ": not a valid PCD file: " + why);
}

bool parseCount(const std::string& s, std::uint64_t& out) {
  if (s.empty() || s.size() > 12) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  out = v;
  return true;
}

std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + w;
  return s;
}

// The header's entries as its lines give them, before they are checked
// against one another.
struct HeaderEntries {
  std::vector<std::string> fields;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  std::uint64_t width = 0, height = 0, points = 0;
  bool haveWidth = false, haveHeight = false, havePoints = false;
  std::string data;
  int lineNo = 0;                   ///< the header's lines, the DATA line included
  std::map<std::string, int> seen;  ///< key -> its line (FIELDS and COLUMNS are one)
};

// One header line as text: no white space alone (PCL's header parser ends
// the header there, then reads the file without fields: SIGSEGV), no
// control or non-ASCII bytes. Returns the line without its '\r' or BOM.
std::string headerLine(const std::string& path, std::string line, int lineNo) {
  if (!line.empty() && line.find_first_not_of(" \t\r") == std::string::npos)
    failPcd(path, "line " + std::to_string(lineNo) + " of the header is white space alone");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (lineNo == 1) stripUtf8Bom(line);
  for (char c : line) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x09 || (u > 0x0d && u < 0x20) || u >= 0x7f)
      failPcd(path, "line " + std::to_string(lineNo) + " of the header is not text");
  }
  return line;
}

std::vector<std::uint64_t> parseSizes(const std::string& path,
                                      const std::vector<std::string>& values) {
  std::vector<std::uint64_t> sizes;
  for (const std::string& v : values) {
    std::uint64_t s = 0;
    if (!parseCount(v, s) || (s != 1 && s != 2 && s != 4 && s != 8))
      failPcd(path, "SIZE '" + v + "' is not 1, 2, 4 or 8");
    sizes.push_back(s);
  }
  return sizes;
}

std::vector<char> parseTypes(const std::string& path, const std::vector<std::string>& values) {
  std::vector<char> types;
  for (const std::string& v : values) {
    if (v.size() != 1 || (v[0] != 'F' && v[0] != 'I' && v[0] != 'U'))
      failPcd(path, "TYPE '" + v + "' is not F, I or U");
    types.push_back(v[0]);
  }
  return types;
}

std::vector<std::uint64_t> parseCounts(const std::string& path,
                                       const std::vector<std::string>& values) {
  std::vector<std::uint64_t> counts;
  for (const std::string& v : values) {
    std::uint64_t c = 0;
    if (!parseCount(v, c) || c == 0 || c > 100000)
      failPcd(path, "COUNT '" + v + "' is not a positive integer");
    counts.push_back(c);
  }
  return counts;
}

// VIEWPOINT tx ty tz qw qx qy qz: PCL reads them with atof, garbage as 0.
void checkViewpoint(const std::string& path, const std::vector<std::string>& values, int lineNo) {
  bool numbers = values.size() == 7;
  for (const std::string& v : values) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    numbers = numbers && !v.empty() && end == v.c_str() + v.size() && std::isfinite(x);
  }
  if (!numbers) {
    failPcd(path, "VIEWPOINT on line " + std::to_string(lineNo) +
                      " needs 7 numbers (tx ty tz qw qx qy qz), got '" + joined(values) + "'");
  }
}

// One entry of the header into `e`.
void parseEntry(const std::string& path, const std::string& key,
                const std::vector<std::string>& values, HeaderEntries& e) {
  const auto one = [&](std::uint64_t& out, bool& have) {
    if (values.size() != 1 || !parseCount(values[0], out))
      failPcd(path,
              key + " on line " + std::to_string(e.lineNo) + " needs one non-negative integer");
    have = true;
  };
  if (key == "VERSION") return;
  if (key == "FIELDS" || key == "COLUMNS") {
    e.fields = values;
  } else if (key == "SIZE") {
    e.sizes = parseSizes(path, values);
  } else if (key == "TYPE") {
    e.types = parseTypes(path, values);
  } else if (key == "COUNT") {
    e.counts = parseCounts(path, values);
  } else if (key == "WIDTH") {
    one(e.width, e.haveWidth);
  } else if (key == "HEIGHT") {
    one(e.height, e.haveHeight);
  } else if (key == "POINTS") {
    one(e.points, e.havePoints);
  } else if (key == "VIEWPOINT") {
    checkViewpoint(path, values, e.lineNo);
  } else if (key == "DATA") {
    if (values.size() != 1) failPcd(path, "DATA needs one word");
    e.data = values[0];
    if (e.data != "ascii" && e.data != "binary" && e.data != "binary_compressed")
      failPcd(path, "DATA '" + e.data + "' is not ascii, binary or binary_compressed");
  } else {
    failPcd(path, "unknown header entry '" + key + "' on line " + std::to_string(e.lineNo));
  }
}

// The header's lines up to DATA; a header is short: megabytes of binary
// are not scanned for one.
HeaderEntries readEntries(const std::string& path, std::istream& in) {
  HeaderEntries e;
  std::string line;
  while (e.data.empty()) {
    if (!std::getline(in, line)) failPcd(path, "the header ends before its DATA line");
    ++e.lineNo;
    if (line.size() > 65536 || e.lineNo > 1000) failPcd(path, "no PCD header found");
    std::istringstream words(headerLine(path, line, e.lineNo));
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    std::vector<std::string> values;
    for (std::string w; words >> w;) values.push_back(w);
    const std::string entry = key == "COLUMNS" ? "FIELDS" : key;
    if (const auto [first, fresh] = e.seen.emplace(entry, e.lineNo); !fresh) {
      failPcd(path, "line " + std::to_string(e.lineNo) + ": a second " + key +
                        " line (the first is line " + std::to_string(first->second) + ")");
    }
    parseEntry(path, key, values, e);
  }
  return e;
}

// The entries against one another: a size, type and count per field,
// WIDTH x HEIGHT = POINTS. Fills in the defaults (HEIGHT 1, COUNT 1).
void checkEntries(const std::string& path, HeaderEntries& e) {
  const std::size_t n = e.fields.size();
  if (n == 0) failPcd(path, "no FIELDS line");
  const auto sameCount = [&](std::size_t k, const char* what) {
    if (k != n)
      failPcd(path,
              std::to_string(n) + " FIELDS but " + std::to_string(k) + " " + what + " entries");
  };
  sameCount(e.sizes.size(), "SIZE");
  sameCount(e.types.size(), "TYPE");
  if (e.counts.empty()) e.counts.assign(n, 1);
  sameCount(e.counts.size(), "COUNT");
  for (std::size_t i = 0; i < n; ++i) {
    if (e.types[i] == 'F' && e.sizes[i] != 4 && e.sizes[i] != 8)
      failPcd(path, "field " + e.fields[i] + " is F with SIZE " + std::to_string(e.sizes[i]));
  }
  if (!e.haveWidth) failPcd(path, "no WIDTH line");
  if (!e.haveHeight) e.height = 1;
  if (!e.havePoints) e.points = e.width * e.height;
  if (e.width * e.height != e.points) {
    failPcd(path, "WIDTH x HEIGHT = " + std::to_string(e.width * e.height) +
                      " but POINTS = " + std::to_string(e.points));
  }
}

// The header's layout: each field's offset in a point, as PCL lays it out.
PcdHeader layout(const HeaderEntries& e) {
  PcdHeader h;
  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < e.fields.size(); ++i) {
    PcdField f;
    f.name = e.fields[i];
    f.size = static_cast<std::uint32_t>(e.sizes[i]);
    f.type = e.types[i];
    f.count = static_cast<std::uint32_t>(e.counts[i]);
    f.offset = offset;
    offset += e.sizes[i] * e.counts[i];
    h.fields.push_back(f);
  }
  h.width = e.width;
  h.height = e.height;
  h.points = e.points;
  h.pointSize = offset;
  h.data = e.data;
  return h;
}

// An ascii body holds a character and a separator per value at least: a
// count beyond that is not in the file (and PCL would allocate it first).
void checkAsciiRoom(const std::string& path, const HeaderEntries& e, std::uint64_t remaining) {
  std::uint64_t values = 0;
  for (std::uint64_t c : e.counts) values += c;
  if (values > 0 && e.points > (remaining + 1) / (2 * values)) {
    failPcd(path, "truncated: " + std::to_string(e.points) + " points of " +
                      std::to_string(values) + " values need at least " + std::to_string(e.points) +
                      " x " + std::to_string(2 * values) + " bytes of text, the file has " +
                      std::to_string(remaining));
  }
}

// A binary_compressed body: its two sizes against the file and the header.
void checkCompressedBody(const std::string& path, std::istream& in, const PcdHeader& h,
                         std::uint64_t dataBytes) {
  const std::uint64_t remaining = h.fileSize - h.dataOffset;
  std::uint32_t sizesWord[2] = {0, 0};
  if (remaining < 8 || !in.read(reinterpret_cast<char*>(sizesWord), 8))
    failPcd(path, "truncated before the compressed sizes");
  const std::uint64_t compressed = sizesWord[0];
  const std::uint64_t uncompressed = sizesWord[1];
  if (compressed > remaining - 8) {
    failPcd(path, "truncated: compressed data of " + std::to_string(compressed) +
                      " bytes, the file has " + std::to_string(remaining - 8));
  }
  if (uncompressed != dataBytes) {
    failPcd(path, "the compressed data unpacks to " + std::to_string(uncompressed) +
                      " bytes, the header promises " + std::to_string(dataBytes));
  }
  if (h.points > 0 && compressed == 0) failPcd(path, "no compressed data");
  refuseTrailingData(path, "PCD", h.dataOffset + 8 + compressed, h.fileSize);
}

// The body's size against the file: a binary body first, as a count no
// file could hold is a truncation, whatever its size.
void checkBody(const std::string& path, std::istream& in, const HeaderEntries& e,
               const PcdHeader& h) {
  if (h.points > 0 && h.pointSize > std::numeric_limits<std::uint64_t>::max() / h.points)
    failPcd(path, "POINTS is absurdly large");
  const std::uint64_t dataBytes = h.points * h.pointSize;
  const std::uint64_t remaining = h.fileSize > h.dataOffset ? h.fileSize - h.dataOffset : 0;
  if (h.data == "binary" && remaining < dataBytes) {
    failPcd(path, "truncated: " + std::to_string(h.points) + " points of " +
                      std::to_string(h.pointSize) + " bytes need " + std::to_string(dataBytes) +
                      " bytes, the file has " + std::to_string(remaining));
  }
  if (h.data == "ascii" && h.points > 0) checkAsciiRoom(path, e, remaining);
  if (dataBytes > (std::uint64_t(1) << 34)) failPcd(path, "the data would take more than 16 GiB");
  if (h.data == "binary_compressed") checkCompressedBody(path, in, h, dataBytes);
  if (h.data == "binary") {
    refuseTextBody(path, "PCD", h.dataOffset, remaining);
    refuseTrailingData(path, "PCD", h.dataOffset + dataBytes, h.fileSize);
  }
}

}  // namespace

const PcdField* PcdHeader::find(const std::string& fieldName) const {
  for (const PcdField& f : fields) {
    if (f.name == fieldName) return &f;
  }
  return nullptr;
}

PcdHeader checkPcdFile(const std::string& path) {
  std::error_code ec;
  const std::uint64_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  HeaderEntries entries = readEntries(path, in);
  checkEntries(path, entries);
  PcdHeader h = layout(entries);
  h.dataOffset = static_cast<std::uint64_t>(in.tellg());
  h.fileSize = fileSize;
  checkBody(path, in, entries, h);
  if (h.data == "ascii") checkPcdAsciiBody(path, h, static_cast<std::uint64_t>(entries.lineNo));
  return h;
}

}  // namespace pbpr::io
