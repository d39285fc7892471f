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

[[noreturn]] void fail(const std::string& path, const std::string& why) {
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

  std::vector<std::string> fields;
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  std::uint64_t width = 0, height = 0, points = 0;
  bool haveWidth = false, haveHeight = false, havePoints = false;
  std::string data;
  std::string line;
  int lineNo = 0;
  std::map<std::string, int> seen;  // header key -> its line (FIELDS and COLUMNS are one)
  // A header is short: refuse to scan megabytes of binary for one.
  while (data.empty()) {
    if (!std::getline(in, line)) fail(path, "the header ends before its DATA line");
    ++lineNo;
    if (line.size() > 65536 || lineNo > 1000) fail(path, "no PCD header found");
    // PCL's header parser ends the header at a line of white space alone ("\r", a blank
    // line of a CRLF file), then reads the file without fields: SIGSEGV.
    if (!line.empty() && line.find_first_not_of(" \t\r") == std::string::npos)
      fail(path, "line " + std::to_string(lineNo) + " of the header is white space alone");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineNo == 1) stripUtf8Bom(line);
    for (char c : line) {
      if (static_cast<unsigned char>(c) < 0x09 ||
          (static_cast<unsigned char>(c) > 0x0d && static_cast<unsigned char>(c) < 0x20) ||
          static_cast<unsigned char>(c) >= 0x7f) {
        fail(path, "line " + std::to_string(lineNo) + " of the header is not text");
      }
    }
    std::istringstream words(line);
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    std::vector<std::string> values;
    for (std::string w; words >> w;) values.push_back(w);
    const std::string entry = key == "COLUMNS" ? "FIELDS" : key;
    if (const auto [first, fresh] = seen.emplace(entry, lineNo); !fresh) {
      fail(path, "line " + std::to_string(lineNo) + ": a second " + key +
                     " line (the first is line " + std::to_string(first->second) + ")");
    }
    auto one = [&](std::uint64_t& out) {
      if (values.size() != 1 || !parseCount(values[0], out)) {
        fail(path, key + " on line " + std::to_string(lineNo) + " needs one non-negative integer");
      }
    };
    if (key == "VERSION") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      fields = values;
    } else if (key == "SIZE") {
      sizes.clear();
      for (const std::string& v : values) {
        std::uint64_t s = 0;
        if (!parseCount(v, s) || (s != 1 && s != 2 && s != 4 && s != 8)) {
          fail(path, "SIZE '" + v + "' is not 1, 2, 4 or 8");
        }
        sizes.push_back(s);
      }
    } else if (key == "TYPE") {
      types.clear();
      for (const std::string& v : values) {
        if (v.size() != 1 || (v[0] != 'F' && v[0] != 'I' && v[0] != 'U')) {
          fail(path, "TYPE '" + v + "' is not F, I or U");
        }
        types.push_back(v[0]);
      }
    } else if (key == "COUNT") {
      counts.clear();
      for (const std::string& v : values) {
        std::uint64_t c = 0;
        if (!parseCount(v, c) || c == 0 || c > 100000)
          fail(path, "COUNT '" + v + "' is not a positive integer");
        counts.push_back(c);
      }
    } else if (key == "WIDTH") {
      one(width);
      haveWidth = true;
    } else if (key == "HEIGHT") {
      one(height);
      haveHeight = true;
    } else if (key == "POINTS") {
      one(points);
      havePoints = true;
    } else if (key == "VIEWPOINT") {
      // tx ty tz qw qx qy qz: PCL reads them with atof, garbage as 0.
      bool numbers = values.size() == 7;
      for (const std::string& v : values) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        numbers = numbers && !v.empty() && end == v.c_str() + v.size() && std::isfinite(x);
      }
      if (!numbers) {
        fail(path, "VIEWPOINT on line " + std::to_string(lineNo) +
                       " needs 7 numbers (tx ty tz qw qx qy qz), got '" + joined(values) + "'");
      }
    } else if (key == "DATA") {
      if (values.size() != 1) fail(path, "DATA needs one word");
      data = values[0];
      if (data != "ascii" && data != "binary" && data != "binary_compressed") {
        fail(path, "DATA '" + data + "' is not ascii, binary or binary_compressed");
      }
    } else {
      fail(path, "unknown header entry '" + key + "' on line " + std::to_string(lineNo));
    }
  }

  if (fields.empty()) fail(path, "no FIELDS line");
  if (sizes.size() != fields.size())
    fail(path, std::to_string(fields.size()) + " FIELDS but " + std::to_string(sizes.size()) +
                   " SIZE entries");
  if (types.size() != fields.size())
    fail(path, std::to_string(fields.size()) + " FIELDS but " + std::to_string(types.size()) +
                   " TYPE entries");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size())
    fail(path, std::to_string(fields.size()) + " FIELDS but " + std::to_string(counts.size()) +
                   " COUNT entries");
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (types[i] == 'F' && sizes[i] != 4 && sizes[i] != 8)
      fail(path, "field " + fields[i] + " is F with SIZE " + std::to_string(sizes[i]));
  }
  if (!haveWidth) fail(path, "no WIDTH line");
  if (!haveHeight) height = 1;
  if (!havePoints) points = width * height;
  if (width * height != points) {
    fail(path, "WIDTH x HEIGHT = " + std::to_string(width * height) +
                   " but POINTS = " + std::to_string(points));
  }
  std::uint64_t pointSize = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) pointSize += sizes[i] * counts[i];
  if (points > 0 && pointSize > std::numeric_limits<std::uint64_t>::max() / points)
    fail(path, "POINTS is absurdly large");
  const std::uint64_t dataBytes = points * pointSize;

  const std::uint64_t headerEnd = static_cast<std::uint64_t>(in.tellg());
  const std::uint64_t remaining = fileSize > headerEnd ? fileSize - headerEnd : 0;
  // A binary body is compared with the file first: a count no file could
  // hold is a truncation, whatever its size.
  if (data == "binary" && remaining < dataBytes) {
    fail(path, "truncated: " + std::to_string(points) + " points of " + std::to_string(pointSize) +
                   " bytes need " + std::to_string(dataBytes) + " bytes, the file has " +
                   std::to_string(remaining));
  }
  if (data == "ascii" && points > 0) {
    // Every value takes a character and a separator at least: a count
    // beyond that is not in the file (and PCL would allocate it first).
    std::uint64_t values = 0;
    for (std::uint64_t c : counts) values += c;
    if (values > 0 && points > (remaining + 1) / (2 * values)) {
      fail(path, "truncated: " + std::to_string(points) + " points of " + std::to_string(values) +
                     " values need at least " + std::to_string(points) + " x " +
                     std::to_string(2 * values) + " bytes of text, the file has " +
                     std::to_string(remaining));
    }
  }
  if (dataBytes > (std::uint64_t(1) << 34)) fail(path, "the data would take more than 16 GiB");
  if (data == "binary_compressed") {
    std::uint32_t sizesWord[2] = {0, 0};
    if (remaining < 8 || !in.read(reinterpret_cast<char*>(sizesWord), 8))
      fail(path, "truncated before the compressed sizes");
    const std::uint64_t compressed = sizesWord[0];
    const std::uint64_t uncompressed = sizesWord[1];
    if (compressed > remaining - 8) {
      fail(path, "truncated: compressed data of " + std::to_string(compressed) +
                     " bytes, the file has " + std::to_string(remaining - 8));
    }
    if (uncompressed != dataBytes) {
      fail(path, "the compressed data unpacks to " + std::to_string(uncompressed) +
                     " bytes, the header promises " + std::to_string(dataBytes));
    }
    if (points > 0 && compressed == 0) fail(path, "no compressed data");
    refuseTrailingData(path, "PCD", headerEnd + 8 + compressed, fileSize);
  }
  if (data == "binary") {
    refuseTextBody(path, "PCD", headerEnd, remaining);
    refuseTrailingData(path, "PCD", headerEnd + dataBytes, fileSize);
  }

  PcdHeader h;
  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    PcdField f;
    f.name = fields[i];
    f.size = static_cast<std::uint32_t>(sizes[i]);
    f.type = types[i];
    f.count = static_cast<std::uint32_t>(counts[i]);
    f.offset = offset;
    offset += sizes[i] * counts[i];
    h.fields.push_back(f);
  }
  h.width = width;
  h.height = height;
  h.points = points;
  h.pointSize = pointSize;
  h.data = data;
  h.dataOffset = headerEnd;
  h.fileSize = fileSize;
  if (data == "ascii") checkPcdAsciiBody(path, h, static_cast<std::uint64_t>(lineNo));
  return h;
}

}  // namespace pbpr::io
