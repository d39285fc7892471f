// COPC's structures read and written byte by byte (little endian, as LAS),
// and the hierarchy walked from the root page with every check a reader
// needs before it seeks to a chunk.
#include "io/formats/laz/copc_format.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "io/formats/las/las_header.h"
#include "io/formats/laz/laz_file.h"

namespace pbpr::io::copc {
namespace {

template <typename T>
T get(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <typename T>
void put(std::vector<std::uint8_t>& out, T v) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), b, b + sizeof v);
}

std::vector<std::uint8_t> readBytes(std::ifstream& in, const std::string& path,
                                    std::uint64_t offset, std::uint64_t size, const char* what) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    throw Error(path + ": cannot read " + what + " (" + std::to_string(size) + " bytes at " +
                std::to_string(offset) + ")");
  }
  return bytes;
}

using KeyTuple = std::tuple<std::int32_t, std::int32_t, std::int32_t, std::int32_t>;

KeyTuple tupleOf(const stream::NodeKey& k) {
  return {k.depth, k.x, k.y, k.z};
}

bool keyInCube(const stream::NodeKey& k) {
  if (k.depth < 0 || k.depth > kMaxDepth) return false;
  const std::int64_t cells = std::int64_t(1) << k.depth;
  return k.x >= 0 && k.y >= 0 && k.z >= 0 && k.x < cells && k.y < cells && k.z < cells;
}

// The copc info VLR among the VLRs the LAZ container found.
CopcInfo findInfo(const std::string& path, std::ifstream& in, const std::vector<laz::Vlr>& vlrs) {
  for (const laz::Vlr& v : vlrs) {
    if (v.userId != "copc" || v.recordId != kInfoRecordId) continue;
    if (v.size < kInfoBytes) throw Error(path + ": the copc info VLR is shorter than 160 bytes");
    return parseInfo(readBytes(in, path, v.offset, kInfoBytes, "the copc info VLR").data());
  }
  throw Error(path + ": no copc info VLR (user \"copc\", record 1): not a COPC file");
}

struct Walk {
  const std::string& path;
  const CopcHeader& header;
  std::ifstream& in;
  std::set<std::uint64_t> pages;
  std::map<KeyTuple, HierarchyEntry> nodes;
  struct Page {
    std::uint64_t offset = 0, size = 0;
    std::string from;
  };
  std::vector<Page> toRead;
};

void checkNode(const Walk& w, const HierarchyEntry& e) {
  const std::string where = w.path + ": node " + keyText(e.key);
  if (e.pointCount < -1) throw Error(where + ": point count " + std::to_string(e.pointCount));
  if (e.pointCount == 0) return;
  if (e.byteSize <= 0)
    throw Error(where + ": " + std::to_string(e.pointCount) + " points in " +
                std::to_string(e.byteSize) + " bytes");
  if (e.offset < w.header.pointDataOffset + 8 || e.offset > w.header.fileSize ||
      std::uint64_t(e.byteSize) > w.header.fileSize - e.offset) {
    throw Error(where + ": its chunk (" + std::to_string(e.byteSize) + " bytes at " +
                std::to_string(e.offset) + ") lies outside the point data of the file's " +
                std::to_string(w.header.fileSize) + " bytes");
  }
  if (std::uint64_t(e.pointCount) > w.header.points) {
    throw Error(where + ": " + std::to_string(e.pointCount) + " points, more than the header's " +
                std::to_string(w.header.points));
  }
}

// Reads one page: its nodes into w.nodes, its child pages onto w.toRead
// (a list, not recursion: a chain of pages as long as the file allows
// does not run out of stack).
void readPage(Walk& w, std::uint64_t offset, std::uint64_t size, const std::string& from) {
  const std::string page = "hierarchy page at " + std::to_string(offset) + " (" + from + ")";
  if (size == 0 || size % kEntryBytes != 0)
    throw Error(w.path + ": " + page + ": size " + std::to_string(size) +
                " is not a multiple of 32 bytes");
  if (offset > w.header.fileSize || size > w.header.fileSize - offset)
    throw Error(w.path + ": " + page + ": its " + std::to_string(size) +
                " bytes run past the end of the file (" + std::to_string(w.header.fileSize) +
                " bytes)");
  if (!w.pages.insert(offset).second)
    throw Error(w.path + ": " + page + " is reached twice: the hierarchy has a cycle");
  const auto bytes = readBytes(w.in, w.path, offset, size, "a hierarchy page");
  for (const HierarchyEntry& e : parsePage(bytes.data(), bytes.size())) {
    if (!keyInCube(e.key))
      throw Error(w.path + ": " + page + ": key " + keyText(e.key) + " lies outside the octree");
    if (e.pointCount == -1) {
      if (e.byteSize <= 0)
        throw Error(w.path + ": child page of node " + keyText(e.key) + ": size " +
                    std::to_string(e.byteSize));
      w.toRead.push_back(
          {e.offset, std::uint64_t(e.byteSize), "child page of node " + keyText(e.key)});
      continue;
    }
    checkNode(w, e);
    if (!w.nodes.emplace(tupleOf(e.key), e).second)
      throw Error(w.path + ": node " + keyText(e.key) + " appears twice in the hierarchy");
  }
}

stream::NodeInfo nodeInfoOf(const CopcHeader& h, const HierarchyEntry& e,
                            const glm::dvec3& origin) {
  stream::NodeInfo n;
  n.key = e.key;
  n.points = std::uint64_t(std::max(e.pointCount, 0));
  n.bytes = e.pointCount > 0 ? std::uint64_t(e.byteSize) : 0;
  glm::dvec3 lo, hi;
  nodeCell(h.info, e.key, lo, hi);
  n.box.min = glm::vec3(lo - origin);
  n.box.max = glm::vec3(hi - origin);
  n.box.empty = false;
  return n;
}

}  // namespace

void nodeCell(const CopcInfo& info, const stream::NodeKey& key, glm::dvec3& lo, glm::dvec3& hi) {
  const double edge = 2.0 * info.halfSize / double(std::int64_t(1) << key.depth);
  const glm::dvec3 corner = info.centre - glm::dvec3(info.halfSize);
  lo = corner + edge * glm::dvec3(key.x, key.y, key.z);
  hi = lo + glm::dvec3(edge);
}

std::string keyText(const stream::NodeKey& key) {
  return std::to_string(key.depth) + "-" + std::to_string(key.x) + "-" + std::to_string(key.y) +
         "-" + std::to_string(key.z);
}

CopcInfo parseInfo(const std::uint8_t* d) {
  CopcInfo i;
  i.centre = {get<double>(d), get<double>(d + 8), get<double>(d + 16)};
  i.halfSize = get<double>(d + 24);
  i.spacing = get<double>(d + 32);
  i.rootPageOffset = get<std::uint64_t>(d + 40);
  i.rootPageSize = get<std::uint64_t>(d + 48);
  i.gpsTimeMin = get<double>(d + 56);
  i.gpsTimeMax = get<double>(d + 64);
  return i;
}

void appendInfo(const CopcInfo& i, std::vector<std::uint8_t>& out) {
  for (int k = 0; k < 3; ++k) put(out, i.centre[k]);
  put(out, i.halfSize);
  put(out, i.spacing);
  put(out, i.rootPageOffset);
  put(out, i.rootPageSize);
  put(out, i.gpsTimeMin);
  put(out, i.gpsTimeMax);
  out.insert(out.end(), 11 * 8, 0);  // reserved
}

std::vector<HierarchyEntry> parsePage(const std::uint8_t* data, std::size_t size) {
  std::vector<HierarchyEntry> entries(size / kEntryBytes);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::uint8_t* p = data + i * kEntryBytes;
    HierarchyEntry& e = entries[i];
    e.key = {get<std::int32_t>(p), get<std::int32_t>(p + 4), get<std::int32_t>(p + 8),
             get<std::int32_t>(p + 12)};
    e.offset = get<std::uint64_t>(p + 16);
    e.byteSize = get<std::int32_t>(p + 24);
    e.pointCount = get<std::int32_t>(p + 28);
  }
  return entries;
}

void appendEntry(const HierarchyEntry& e, std::vector<std::uint8_t>& out) {
  put(out, e.key.depth);
  put(out, e.key.x);
  put(out, e.key.y);
  put(out, e.key.z);
  put(out, e.offset);
  put(out, e.byteSize);
  put(out, e.pointCount);
}

void appendLaszipVlr(const std::vector<laz::Item>& items, std::vector<std::uint8_t>& out) {
  put<std::uint16_t>(out, 3);  // compressor: layered and chunked (point14)
  put<std::uint16_t>(out, 0);  // coder: arithmetic
  put<std::uint8_t>(out, 3);   // LASzip version 3.4 revision 3
  put<std::uint8_t>(out, 4);
  put<std::uint16_t>(out, 3);
  put<std::uint32_t>(out, 0);            // options
  put<std::uint32_t>(out, 0xffffffffu);  // chunk size: variable
  put<std::int64_t>(out, -1);            // special EVLRs: none
  put<std::int64_t>(out, -1);
  put<std::uint16_t>(out, static_cast<std::uint16_t>(items.size()));
  for (const laz::Item& item : items) {
    put(out, static_cast<std::uint16_t>(item.type));
    put(out, item.size);
    put(out, item.version);
  }
}

CopcHeader readCopcHeader(const std::string& path) {
  const LasHeader las = readLasHeader(path, LasStorage::Laz);
  const LasHeaderInfo& i = las.info;
  if (i.versionMajor != 1 || i.versionMinor != 4)
    throw Error(path + ": COPC needs LAS 1.4, the header says " + std::to_string(i.versionMajor) +
                "." + std::to_string(i.versionMinor));
  if (i.pointFormat < 6 || i.pointFormat > 8)
    throw Error(path + ": COPC holds point formats 6, 7 or 8, the header says " +
                std::to_string(i.pointFormat));
  const std::vector<laz::Vlr> vlrs = laz::readVlrs(path, las);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  CopcHeader c;
  c.info = findInfo(path, in, vlrs);
  const auto laszip = std::find_if(vlrs.begin(), vlrs.end(), [](const laz::Vlr& v) {
    return v.userId == "laszip encoded" && v.recordId == kLaszipRecordId;
  });
  if (laszip == vlrs.end()) throw Error(path + ": no laszip VLR: not a LAZ file");
  const auto bytes = readBytes(in, path, laszip->offset, laszip->size, "the laszip VLR");
  const laz::LaszipVlr vlr = laz::parseLaszipVlr(path, bytes.data(), bytes.size());
  laz::checkLaszipVlr(path, vlr, las);
  c.items = vlr.items;
  c.pointFormat = i.pointFormat;
  c.recordLength = i.recordLength;
  c.pointDataOffset = las.pointDataOffset;
  c.points = i.headerPoints;
  c.fileSize = las.fileSize;
  c.scale = i.scale;
  c.offset = i.offset;
  c.boundsMin = i.boundsMin;
  c.boundsMax = i.boundsMax;
  if (!(c.info.halfSize > 0.0) || !std::isfinite(c.info.halfSize) ||
      !std::isfinite(c.info.centre.x + c.info.centre.y + c.info.centre.z))
    throw Error(path + ": the copc info VLR's cube (half size " + std::to_string(c.info.halfSize) +
                ") is not usable");
  return c;
}

std::vector<stream::NodeInfo> readHierarchy(const std::string& path, const CopcHeader& header,
                                            const glm::dvec3& origin,
                                            std::vector<HierarchyEntry>& entries) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  Walk w{path, header, in, {}, {}, {}};
  w.toRead.push_back({header.info.rootPageOffset, header.info.rootPageSize, "the root page"});
  while (!w.toRead.empty()) {
    const Walk::Page page = std::move(w.toRead.back());
    w.toRead.pop_back();
    readPage(w, page.offset, page.size, page.from);
  }
  if (!w.nodes.count({0, 0, 0, 0})) throw Error(path + ": the hierarchy has no root node 0-0-0-0");
  std::uint64_t total = 0;
  std::map<KeyTuple, std::int64_t> index;
  std::vector<stream::NodeInfo> nodes;
  entries.clear();
  // The map orders keys by depth first: every parent is placed before its
  // children.
  for (const auto& [tuple, e] : w.nodes) {
    std::int64_t parent = -1;
    if (e.key.depth > 0) {
      const auto it = index.find({e.key.depth - 1, e.key.x / 2, e.key.y / 2, e.key.z / 2});
      if (it == index.end())
        throw Error(path + ": node " + keyText(e.key) + " has no parent in the hierarchy");
      parent = it->second;
    }
    index[tuple] = std::int64_t(nodes.size());
    nodes.push_back(nodeInfoOf(header, e, origin));
    nodes.back().parent = parent;
    entries.push_back(e);
    total += nodes.back().points;
  }
  if (total != header.points) {
    throw Error(path + ": the hierarchy's nodes hold " + std::to_string(total) +
                " points, the header says " + std::to_string(header.points));
  }
  return nodes;
}

}  // namespace pbpr::io::copc
