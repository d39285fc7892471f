// The format table and the dispatch through it: a file's row from its
// extension and its first bytes, then the row's readers in order.
#include "io/format_table.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/formats/e57/e57_reader.h"
#include "io/point_sink.h"
#include "io/utf8_bom.h"

namespace pbpr::io {
namespace {

// --- adapters: each kind of reader as a row's two functions -----------------

// The readers that decode blocks into a sink (point_sink.h).
struct PlyFast {
  template <class Sink>
  static bool read(const std::string& p, ReadContext& c, Sink& s) {
    return readPlyFast(p, c, s);
  }
};
struct PcdFast {
  template <class Sink>
  static bool read(const std::string& p, ReadContext& c, Sink& s) {
    return readPcdFast(p, c, s);
  }
};
struct LasFast {
  template <class Sink>
  static bool read(const std::string& p, ReadContext& c, Sink& s) {
    return readLasFast(p, c, s);
  }
};
struct LazFast {
  template <class Sink>
  static bool read(const std::string& p, ReadContext& c, Sink& s) {
    return readLazFast(p, c, s);
  }
};
struct SplatFast {
  template <class Sink>
  static bool read(const std::string& p, ReadContext& c, Sink& s) {
    return readSplatFast(p, c, s);
  }
};

template <class Reader>
bool sinkIntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                   std::size_t& dropped) {
  CloudSink sink(cloud);
  if (!Reader::read(path, context, sink)) return false;
  dropped = sink.dropped();
  return true;
}

template <class Reader>
bool sinkIntoScan(const std::string& path, ReadContext& context, RawScan& scan) {
  ScanSink sink(scan);
  return Reader::read(path, context, sink);
}

// The readers that return one RawScan (raw_scan.h): they report their start.
struct PclPly {
  static constexpr const char* kName = "PCL PLYReader";
  static RawScan read(const std::string& p) { return readPly(p); }
};
struct PclPcd {
  static constexpr const char* kName = "PCL PCDReader";
  static RawScan read(const std::string& p) { return readPcd(p); }
};
struct ObjVertices {
  static constexpr const char* kName = "OBJ";
  static RawScan read(const std::string& p) { return readObj(p); }
};
struct TextLines {
  static constexpr const char* kName = "text";
  static RawScan read(const std::string& p) { return readText(p); }
};

template <class Reader>
bool rawIntoScan(const std::string& path, ReadContext& context, RawScan& scan) {
  std::error_code ec;
  context.report(path, "reading", 0, std::filesystem::file_size(path, ec));
  context.reader = Reader::kName;
  scan = Reader::read(path);
  return true;
}

template <class Reader>
bool rawIntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                  std::size_t& dropped) {
  RawScan scan;
  rawIntoScan<Reader>(path, context, scan);
  dropped = scan.droppedNonFinite;
  if (!scan.xyz.empty()) cloud = toPointCloud(std::move(scan));
  return true;
}

// PTX: scan by scan, each choosing its origin, the later ones joining the first's.
bool ptxIntoCloud(const std::string& path, ReadContext& context, PointCloud& cloud,
                  std::size_t& dropped) {
  cloud = PointCloud{};
  dropped = 0;
  const int scans = readPtx(path, context, [&](RawScan&& scan) {
    dropped += scan.droppedNonFinite;
    PointCloud one = toPointCloud(std::move(scan));  // a scan of missing returns stays a scan
    if (cloud.scans.empty()) {
      cloud = std::move(one);  // append() would copy the first scan
    } else {
      cloud.append(one);
    }
  });
  cloud.name = path;
  if (scans == 1 && cloud.scans.size() == 1) cloud.scans[0].source = path;
  return true;
}

bool ptxIntoScan(const std::string& path, ReadContext& context, RawScan& scan) {
  std::vector<RawScan> scans;
  readPtx(path, context, [&](RawScan&& s) { scans.push_back(std::move(s)); });
  if (scans.size() != 1) {
    throw Error(path + ": holds " + std::to_string(scans.size()) +
                " scans, registered by the file itself; a .conf line places one scan: load "
                "the .ptx on its own");
  }
  scan = std::move(scans.front());
  scan.source = path;
  return true;
}

bool confIntoScan(const std::string& path, ReadContext& /*context*/, RawScan& /*scan*/) {
  throw Error(path +
              ": is a .conf: a .conf names point files (.ply, .pcd, ...), not another .conf");
}

// --- probes ------------------------------------------------------------------

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// The head's lines, '\r' removed, blank lines and '#' comments skipped.
std::vector<std::string_view> contentLines(std::string_view head, std::size_t most) {
  std::vector<std::string_view> lines;
  while (!head.empty() && lines.size() < most) {
    const std::size_t end = head.find('\n');
    if (end == std::string_view::npos) break;  // the last line may be cut off
    std::string_view line = head.substr(0, end);
    head.remove_prefix(end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    lines.push_back(line.substr(first));
  }
  return lines;
}

// How many numbers the line holds, split at blanks or commas; -1 when a
// word is not a number.
int numbersOn(std::string_view line) {
  int n = 0;
  std::string word;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    const char c = i < line.size() ? line[i] : ' ';
    if (c != ' ' && c != '\t' && c != ',') {
      word += c;
      continue;
    }
    if (word.empty()) continue;
    char* end = nullptr;
    std::strtod(word.c_str(), &end);
    if (end != word.c_str() + word.size()) return -1;
    ++n;
    word.clear();
  }
  return n;
}

std::string_view firstWord(std::string_view line) {
  return line.substr(0, line.find_first_of(" \t"));
}

bool probePly(std::string_view h) {
  return startsWith(h, "ply\n") || startsWith(h, "ply\r");
}
bool probePcd(std::string_view h) {
  if (startsWith(h, "# .PCD")) return true;
  const auto lines = contentLines(h, 1);
  return !lines.empty() && (startsWith(lines[0], "VERSION") || startsWith(lines[0], "FIELDS"));
}
// LAS and LAZ share the signature; LAZ sets bit 7 or 6 of the point
// format byte (104). A header too short to hold it is LAS's to refuse.
bool lasCompressed(std::string_view h) {
  return h.size() > 104 && (static_cast<unsigned char>(h[104]) & 0xc0) != 0;
}
bool probeLas(std::string_view h) {
  return startsWith(h, "LASF") && !lasCompressed(h);
}
bool probeLaz(std::string_view h) {
  return startsWith(h, "LASF") && lasCompressed(h);
}
bool probeE57(std::string_view h) {
  return startsWith(h, "ASTM-E57");
}
bool probePtx(std::string_view h) {
  const auto lines = contentLines(h, 3);
  return lines.size() == 3 && numbersOn(lines[0]) == 1 && numbersOn(lines[1]) == 1 &&
         numbersOn(lines[2]) == 3 && lines[0].find_first_of(".eE,") == std::string_view::npos &&
         lines[1].find_first_of(".eE,") == std::string_view::npos;
}
bool probeObj(std::string_view h) {
  const auto lines = contentLines(h, 1);
  if (lines.empty()) return false;
  const std::string_view w = firstWord(lines[0]);
  for (const char* key : {"v", "vn", "vt", "vp", "f", "l", "o", "g", "s", "mtllib", "usemtl"}) {
    if (w == key) return true;
  }
  return false;
}
bool probeConf(std::string_view h) {
  const auto lines = contentLines(h, 1);
  if (lines.empty()) return false;
  const std::string_view w = firstWord(lines[0]);
  return w == "camera" || w == "bmesh" || w == "mesh";
}
bool probeText(std::string_view h) {
  const auto lines = contentLines(h, 1);
  return !lines.empty() && numbersOn(lines[0]) >= 3;
}
// A .splat has no header: nothing in its first bytes says what it is, so
// only its extension names it.
bool probeSplat(std::string_view /*head*/) {
  return false;
}

// --- the table ---------------------------------------------------------------

const FormatReader kPbprPly{"pbpr",
                            "binary PLY and vertex-only ASCII PLY, in blocks into the cloud",
                            sinkIntoCloud<PlyFast>, sinkIntoScan<PlyFast>};
const FormatReader kPclPly{"pcl", "PCL's PLYReader: range grids, faces, lists",
                           rawIntoCloud<PclPly>, rawIntoScan<PclPly>};
const FormatReader kPbprPcd{"pbpr", "DATA binary, in blocks into the cloud", sinkIntoCloud<PcdFast>,
                            sinkIntoScan<PcdFast>};
const FormatReader kPclPcd{"pcl", "PCL's PCDReader: ascii, binary, binary_compressed",
                           rawIntoCloud<PclPcd>, rawIntoScan<PclPcd>};

// In the order content probes are tried: magic numbers first (LAS and LAZ
// tell each other apart by the compression bits, so a LAZ file named .las
// is read as LAZ, with a warning).
const std::vector<Format> kFormats = {
    {"ply",
     "Stanford PLY (ASCII or binary; range grids keep rows and columns)",
     {".ply"},
     "'ply' line",
     probePly,
     true,
     kPoints | kColor | kIntensity | kNormals | kGrids,
     {kPbprPly, kPclPly},
     nullptr,
     true,
     false},
    {"pcd",
     "PCL's PCD (ascii, binary, binary_compressed; packed rgb/rgba)",
     {".pcd"},
     "'# .PCD' or 'VERSION' line",
     probePcd,
     true,
     kPoints | kColor | kIntensity | kNormals | kGrids,
     {kPbprPcd, kPclPcd},
     nullptr,
     false,
     false},
    {"las",
     "ASPRS LAS 1.0 to 1.4, point formats 0 to 10",
     {".las"},
     "'LASF', no compression bit",
     probeLas,
     true,
     kPoints | kColor | kIntensity | kClasses | kMetadata,
     {{"pbpr", "every LAS file, in blocks into the cloud", sinkIntoCloud<LasFast>,
       sinkIntoScan<LasFast>}},
     nullptr,
     true,
     false},
    {"laz",
     "LASzip-compressed LAS 1.0 to 1.4 (COPC files read whole), point formats 0 to 10",
     {".laz"},
     "'LASF', compression bit in the point format",
     probeLaz,
     true,
     kPoints | kColor | kIntensity | kClasses | kMetadata,
     {{"pbpr", "every LAZ file, chunks decoded in parallel into the cloud", sinkIntoCloud<LazFast>,
       sinkIntoScan<LazFast>}},
     nullptr,
     true,
     false},
    {"e57",
     "ASTM E57: every data3D scan, registered by its pose (cartesian or spherical)",
     {".e57"},
     "'ASTM-E57'",
     probeE57,
     true,
     kPoints | kColor | kIntensity | kNormals | kScans | kGrids | kMetadata,
     {{"pbpr", "every E57 file, scan by scan", readE57IntoCloud, readE57IntoScan}},
     nullptr,
     false,
     false},
    {"ptx",
     "Leica PTX: registered scans, each with its grid",
     {".ptx"},
     "two lines of one whole number (columns, rows), then three numbers",
     probePtx,
     false,
     kPoints | kColor | kIntensity | kScans | kGrids | kMetadata,
     {{"pbpr", "line parser, scan by scan", ptxIntoCloud, ptxIntoScan}},
     nullptr,
     false,
     false},
    {"obj",
     "Wavefront OBJ: its vertices and vn normals",
     {".obj"},
     "an OBJ keyword (v, vn, f, o, g, ...) first",
     probeObj,
     false,
     kPoints | kNormals,
     {{"pbpr", "line parser", rawIntoCloud<ObjVertices>, rawIntoScan<ObjVertices>}},
     nullptr,
     false,
     false},
    {"conf",
     "Stanford .conf alignment: bmesh FILE tx ty tz qx qy qz qw",
     {".conf"},
     "camera, bmesh or mesh first",
     probeConf,
     false,
     kPoints | kScans,
     {{"pbpr", "each bmesh scan through this table, placed", readConfIntoCloud, confIntoScan}},
     nullptr,
     false,
     true},
    {"text",
     "plain text: x y z [intensity | r g b] a line",
     {".xyz", ".txt", ".pts", ".csv"},
     "a line of 3 or more numbers first",
     probeText,
     false,
     kPoints | kColor | kIntensity,
     {{"pbpr", "line parser", rawIntoCloud<TextLines>, rawIntoScan<TextLines>}},
     nullptr,
     false,
     false},
    {"splat",
     "Gaussian splats as the web viewers store them: 32-byte records (position, scales, RGBA, "
     "rotation)",
     {".splat"},
     "none (no header): the extension",
     probeSplat,
     false,
     kPoints | kColor | kNormals | kSplats,
     {{"pbpr", "32-byte records, in blocks into the cloud", sinkIntoCloud<SplatFast>,
       sinkIntoScan<SplatFast>}},
     nullptr,
     false,
     false},
};

}  // namespace

const std::vector<Format>& formatTable() {
  return kFormats;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

const Format* formatByExtension(const std::string& extension) {
  for (const Format& f : formatTable()) {
    if (std::find(f.extensions.begin(), f.extensions.end(), extension) != f.extensions.end())
      return &f;
  }
  return nullptr;
}

namespace {

std::string fileHead(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (startsWith(head, kUtf8Bom)) head.erase(0, kUtf8Bom.size());
  return head;
}

const Format* formatByContent(std::string_view head, bool magicOnly) {
  for (const Format& f : formatTable()) {
    if ((f.magic || !magicOnly) && f.probe(head)) return &f;
  }
  return nullptr;
}

std::string knownExtensions() {
  std::string known;
  for (const Format& f : formatTable()) {
    for (const std::string& e : f.extensions) known += (known.empty() ? "" : " ") + e;
  }
  return known;
}

}  // namespace

const Format& formatFor(const std::string& path, std::vector<std::string>* warnings) {
  const std::string ext = lowerExtension(path);
  const std::string head = fileHead(path);
  const Format* byExtension = formatByExtension(ext);
  if (byExtension != nullptr && byExtension->probe(head)) return *byExtension;
  const Format* byContent = formatByContent(head, byExtension != nullptr);
  if (byContent == nullptr) {
    if (byExtension != nullptr) return *byExtension;  // its reader names what is wrong
    throw Error(path + ": unknown point file type '" + ext +
                "', and its first bytes are no known format's (known: " + knownExtensions() + ")");
  }
  const std::string named = ext.empty() ? "without an extension" : "named " + ext;
  if (byContent->readers.empty()) {
    throw Error(path + ": " + named + ", but its first bytes are " + byContent->name + "'s (" +
                byContent->signature + "): " + byContent->refusal(path));
  }
  if (warnings != nullptr) {
    warnings->push_back(path + ": " + named + ", but its first bytes are " + byContent->name +
                        "'s (" + byContent->signature + "): read as " + byContent->name);
  }
  return *byContent;
}

std::vector<const FormatReader*> readersFor(const Format& format, const std::string& choice,
                                            const std::string& path) {
  if (format.readers.empty()) throw Error(format.refusal(path));
  std::vector<const FormatReader*> readers;
  for (const FormatReader& r : format.readers) {
    if (choice == r.name) return {&r};
    readers.push_back(&r);
  }
  return readers;  // "auto", or a reader this format does not have
}

void validateReaderChoice(const std::string& choice) {
  if (choice == "auto") return;
  std::string known = "auto";
  for (const Format& f : formatTable()) {
    for (const FormatReader& r : f.readers) {
      if (choice == r.name) return;
      if (known.find(r.name) == std::string::npos) known += std::string(", ") + r.name;
    }
  }
  throw UsageError("unknown reader '" + choice + "' (known: " + known + ")");
}

}  // namespace pbpr::io

namespace pbpr {

std::vector<FormatInfo> formats() {
  static const char* const kYieldNames[] = {"points", "colour", "intensity", "classes", "normals",
                                            "scans",  "grids",  "metadata",  "splats"};
  std::vector<FormatInfo> out;
  for (const io::Format& f : io::formatTable()) {
    FormatInfo info;
    info.name = f.name;
    info.description = f.description;
    info.extensions = f.extensions;
    info.signature = f.signature;
    for (int k = 0; k < 9; ++k) {
      if ((f.yields & (1u << k)) != 0) info.yields.push_back(kYieldNames[k]);
    }
    for (const io::FormatReader& r : f.readers) info.readers.push_back(r.name);
    info.reads = !f.readers.empty();
    info.writes = f.writes;
    out.push_back(std::move(info));
  }
  return out;
}

std::string formatOf(const std::string& path) {
  return io::formatFor(path, nullptr).name;
}

}  // namespace pbpr
