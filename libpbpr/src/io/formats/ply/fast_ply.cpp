// The fast PLY readers: binary PLY (little or big endian) whose first
// element is `vertex` with scalar properties only, and ASCII PLY whose only
// element is `vertex`. A 3D Gaussian splat capture (the INRIA layout: f_dc_*,
// opacity, scale_*, rot_*, properties found by name) yields its Gaussians as
// points (gaussian.h). Anything else, a range grid (Stanford's scans, which
// PCL turns into an organized cloud), `obj_info num_cols` (the same), lists
// in the vertex element, x y z that are not float or double in a binary
// file, colour channels of other types, is declined and read by PCL.
#include <pbpr/error.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <vector>

#include "io/attribute_names.h"
#include "io/binary_values.h"
#include "io/formats/ply/ply_header.h"
#include "io/formats/splat/gaussian.h"
#include "io/line_reader.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "io/text_token.h"
#include "sys/block_file.h"
#include "sys/memory.h"

namespace pbpr::io {
namespace {

// One property the readers use: its place in the vertex (byte offset for
// binary files, column for ASCII ones) and type.
struct Field {
  std::uint32_t offset = 0;
  std::uint32_t column = 0;
  ValueType type = ValueType::Float32;
};

// A 3DGS vertex's Gaussian: its degree-0 colour, opacity, scales and
// rotation (rot_0 is w), and how many higher-degree coefficients (f_rest_*,
// not read) it has.
struct GaussianFields {
  Field dc[3];
  Field opacity;
  Field scale[3];
  Field rot[4];
  int restCount = 0;
};

struct VertexLayout {
  Field x, y, z;
  std::optional<GaussianFields> gaussian;
  std::string gaussianMissing;  ///< some but not all Gaussian properties: the ones missing
  ChannelKind color = ChannelKind::None;
  Field red, green, blue;
  std::optional<Field> intensity;
  bool normals = false;  ///< nx ny nz, any scalar type
  Field nx, ny, nz;
  std::uint32_t stride = 0;       ///< bytes per vertex
  bool floatCoordinates = false;  ///< x, y and z all float32: exact in the cloud's floats
  std::vector<PlyProperty> properties;
};

std::optional<Field> fieldOf(const PlyElement& e, const std::string& name) {
  std::uint32_t offset = 0;
  for (std::uint32_t i = 0; i < e.properties.size(); ++i) {
    const PlyProperty& p = e.properties[i];
    if (p.name == name) return Field{offset, i, plyValueType(p.type)};
    offset += static_cast<std::uint32_t>(plyTypeSize(p.type));
  }
  return std::nullopt;
}

// The Gaussian's fields, when the vertex has every one of them (by name,
// in any order); the names missing when it has an f_dc_* but not all.
void planGaussian(const PlyElement& v, VertexLayout& L) {
  static const char* const kNames[] = {"f_dc_0",  "f_dc_1",  "f_dc_2",  "opacity",
                                       "scale_0", "scale_1", "scale_2", "rot_0",
                                       "rot_1",   "rot_2",   "rot_3"};
  std::optional<Field> found[11];
  std::string missing;
  int present = 0;
  for (int k = 0; k < 11; ++k) {
    found[k] = fieldOf(v, kNames[k]);
    if (found[k]) {
      ++present;
    } else {
      missing += (missing.empty() ? "" : " ") + std::string(kNames[k]);
    }
  }
  if (!found[0] && !found[1] && !found[2]) return;  // no colour coefficient: no Gaussian
  if (present < 11) {
    L.gaussianMissing = missing;
    return;
  }
  GaussianFields g;
  for (int k = 0; k < 3; ++k) {
    g.dc[k] = *found[k];
    g.scale[k] = *found[4 + k];
  }
  g.opacity = *found[3];
  for (int k = 0; k < 4; ++k) g.rot[k] = *found[7 + k];
  for (const PlyProperty& p : v.properties) {
    if (p.name.rfind("f_rest_", 0) == 0) ++g.restCount;
  }
  L.gaussian = g;
  L.color = ChannelKind::None;  // the Gaussian's colour is its f_dc
  L.normals = false;            // and its normal its shortest axis
}

// The layout the fast readers use for this header, or nothing when the
// file is PCL's.
std::optional<VertexLayout> planVertices(const PlyHeader& h) {
  if (h.gridDimensions || h.elements.empty()) return std::nullopt;
  const PlyElement& v = h.elements.front();
  if (v.name != "vertex" || v.hasList) return std::nullopt;
  for (const PlyElement& e : h.elements) {
    if (e.name == "range_grid") return std::nullopt;
  }
  const bool ascii = h.format == PlyHeader::Format::Ascii;
  if (ascii && h.elements.size() != 1) return std::nullopt;
  if (v.fixedSize == 0 || v.fixedSize > (std::uint64_t(1) << 20)) return std::nullopt;

  VertexLayout L;
  L.properties = v.properties;
  L.stride = static_cast<std::uint32_t>(v.fixedSize);
  const auto x = fieldOf(v, "x"), y = fieldOf(v, "y"), z = fieldOf(v, "z");
  if (!x || !y || !z) return std::nullopt;  // PCL's path names the problem
  L.x = *x;
  L.y = *y;
  L.z = *z;
  auto isFloat = [](const Field& f) {
    return f.type == ValueType::Float32 || f.type == ValueType::Float64;
  };
  if (!ascii && !(isFloat(L.x) && isFloat(L.y) && isFloat(L.z))) return std::nullopt;
  L.floatCoordinates = L.x.type == ValueType::Float32 && L.y.type == ValueType::Float32 &&
                       L.z.type == ValueType::Float32;

  const auto find = [&v](const char* name) { return fieldOf(v, name); };
  // Colour: all three channels of one family, of one type we convert.
  bool partial = false;
  if (const auto rgb = names::firstFamily(names::kColorChannels, find, &partial)) {
    const PlyType t = v.properties[(*rgb)[0]->column].type;
    for (const auto& c : *rgb) {
      if (v.properties[c->column].type != t) return std::nullopt;
    }
    L.color = channelKindOf(plyValueType(t));
    if (L.color == ChannelKind::None) return std::nullopt;
    L.red = *(*rgb)[0];
    L.green = *(*rgb)[1];
    L.blue = *(*rgb)[2];
  }
  if (partial) return std::nullopt;  // PCL's path names the problem
  // A packed colour word: PCL's path reads it as PCD's.
  if (names::firstOf(names::kPackedColor, find)) return std::nullopt;
  L.intensity = names::firstOf(names::kIntensity, find);
  if (const auto n = names::firstFamily(names::kNormals, find)) {
    L.normals = true;
    L.nx = *(*n)[0];
    L.ny = *(*n)[1];
    L.nz = *(*n)[2];
  }
  planGaussian(v, L);
  return L;
}

SinkAttributes attributesOf(const VertexLayout& L) {
  SinkAttributes a;
  a.color = L.color != ChannelKind::None || L.gaussian.has_value();
  a.intensity = L.intensity.has_value();
  a.normals = L.normals || L.gaussian.has_value();
  a.splats = L.gaussian.has_value();
  return a;
}

// The spherical-harmonic degree that `rest` higher coefficients (three
// colour channels) stand for: 0 to 3, or -1 for a count no degree gives.
int shDegreeOf(int rest) {
  for (int degree = 0; degree <= 3; ++degree) {
    if (rest == 3 * ((degree + 1) * (degree + 1) - 1)) return degree;
  }
  return -1;
}

// --- binary ------------------------------------------------------------------

// The common layouts (float x y z, uchar colour) are their own
// instantiations: loads of a known type instead of a switch per value.
template <bool Swap, bool FloatXyz, bool ByteColor, class Sink>
void decodeBinary(const char* data, std::size_t count, const VertexLayout& L, Sink& sink) {
  const bool color = L.color != ChannelKind::None;
  for (std::size_t i = 0; i < count; ++i) {
    const char* v = data + i * L.stride;
    glm::dvec3 p;
    if constexpr (FloatXyz) {
      p = glm::dvec3(loadRaw<float, Swap>(v + L.x.offset), loadRaw<float, Swap>(v + L.y.offset),
                     loadRaw<float, Swap>(v + L.z.offset));
    } else {
      p = loadVec3<Swap>(v, L.x, L.y, L.z);
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      sink.dropNonFinite();
      continue;
    }
    sink.add(p);
    if (L.gaussian) {
      const GaussianFields& g = *L.gaussian;
      const auto at = [v](const Field& f) { return loadAsDouble<Swap>(v + f.offset, f.type); };
      addGaussian(sink, gaussianFrom3dgs(
                            loadVec3<Swap>(v, g.dc[0], g.dc[1], g.dc[2]), at(g.opacity),
                            loadVec3<Swap>(v, g.scale[0], g.scale[1], g.scale[2]),
                            glm::dvec4(at(g.rot[0]), at(g.rot[1]), at(g.rot[2]), at(g.rot[3]))));
    } else if constexpr (ByteColor) {
      sink.addColor(glm::u8vec3(static_cast<std::uint8_t>(v[L.red.offset]),
                                static_cast<std::uint8_t>(v[L.green.offset]),
                                static_cast<std::uint8_t>(v[L.blue.offset])));
    } else if (color) {
      sink.addColor(loadChannels<Swap>(v, L.red, L.green, L.blue, L.color));
    }
    if (L.intensity) {
      sink.addIntensity(
          static_cast<float>(loadAsDouble<Swap>(v + L.intensity->offset, L.intensity->type)));
    }
    if (L.normals) {
      sink.addNormal(loadVec3<Swap>(v, L.nx, L.ny, L.nz));
    }
  }
}

template <bool Swap, class Sink>
void decodeBinary(const char* data, std::size_t count, const VertexLayout& L, Sink& sink) {
  const bool byteColor = L.color == ChannelKind::UInt8;
  if (L.floatCoordinates) {
    if (byteColor) return decodeBinary<Swap, true, true>(data, count, L, sink);
    return decodeBinary<Swap, true, false>(data, count, L, sink);
  }
  if (byteColor) return decodeBinary<Swap, false, true>(data, count, L, sink);
  decodeBinary<Swap, false, false>(data, count, L, sink);
}

template <class Sink>
void readBinaryPass(const std::string& path, const PlyHeader& h, const VertexLayout& L,
                    const ReadContext& context, Sink& sink, const char* stage) {
  const std::uint64_t count = h.elements.front().count;
  const std::uint64_t total = h.dataOffset + count * L.stride;
  const bool swap = (h.format == PlyHeader::Format::BinaryBigEndian) != kHostBigEndian;
  const std::uint64_t perBlock = std::max<std::uint64_t>(1, sys::kReadBlockBytes / L.stride);
  sys::BlockBuffer block(static_cast<std::size_t>(std::min(count, perBlock) * L.stride));
  sys::BlockFile file(path, h.dataOffset);
  context.report(path, stage, h.dataOffset, total);
  for (std::uint64_t done = 0; done < count;) {
    const std::size_t n = static_cast<std::size_t>(std::min(perBlock, count - done));
    file.readExactly(block.data(), n * L.stride);
    if (swap) {
      decodeBinary<true>(block.data(), n, L, sink);
    } else {
      decodeBinary<false>(block.data(), n, L, sink);
    }
    done += n;
    context.report(path, stage, h.dataOffset + done * L.stride, total);
  }
}

template <class Sink>
void readBinaryPly(const std::string& path, const PlyHeader& h, const VertexLayout& L,
                   ReadContext& context, Sink& sink) {
  // A body shorter than the header promises, with the byte counts; a text
  // body; data after the last element, when the elements' sizes tell
  // where it ends.
  checkPlyBinaryLayout(path, h);
  const std::uint64_t count = h.elements.front().count;
  const SinkAttributes a = attributesOf(L);
  sys::checkMemory(path, count, Sink::bytesFor(count, a));
  context.reader = h.format == PlyHeader::Format::BinaryBigEndian ? "fast binary PLY (big endian)"
                                                                  : "fast binary PLY";
  sink.begin(count, a);
  readBinaryPass(path, h, L, context, sink, "reading");
  if (sink.endPass(L.floatCoordinates)) {
    readBinaryPass(path, h, L, context, sink, "re-reading");
    sink.endPass(true);
  }
}

// --- ASCII -------------------------------------------------------------------

// The ASCII body, line by line, in blocks. `lineNo` counts the file's own
// lines (the header's included), as an editor shows them.
template <class Sink>
class AsciiVertexParser {
 public:
  AsciiVertexParser(const std::string& path, const PlyHeader& h, const VertexLayout& L, Sink& sink)
      : path_(path), h_(h), L_(L), sink_(sink), values_(L.properties.size()) {}

  void run(const ReadContext& context, const char* stage) {
    vertices_ = 0;
    LineReader lines(path_, h_.dataOffset, static_cast<std::uint64_t>(h_.headerLines));
    context.report(path_, stage, h_.dataOffset, h_.fileSize);
    std::uint64_t reported = 0;
    const char* b = nullptr;
    const char* e = nullptr;
    while (lines.next(b, e)) {
      lineNo_ = lines.lineNo();
      line(b, e);
      if (lines.blocks() != reported) {
        reported = lines.blocks();
        context.report(path_, stage, lines.position(), h_.fileSize);
      }
    }
    context.report(path_, stage, h_.fileSize, h_.fileSize);
  }

  std::uint64_t vertices() const { return vertices_; }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw Error(path_ + ":" + std::to_string(lineNo_) + ": " + why);
  }

  std::string propertyList() const {
    std::string names;
    for (const PlyProperty& p : L_.properties) names += (names.empty() ? "" : " ") + p.name;
    return names;
  }

  [[noreturn]] void wrongCount(const char* q, const char* e, std::size_t parsed) const {
    std::size_t n = parsed;
    while (q < e) {
      while (q < e && isSpaceTabOrReturn(*q)) ++q;
      if (q == e) break;
      ++n;
      while (q < e && !isSpaceTabOrReturn(*q)) ++q;
    }
    fail(std::to_string(n) + " values, the vertex element has " +
         std::to_string(L_.properties.size()) + " properties (" + propertyList() + ")");
  }

  // One token of property k, parsed as its type reads it: floats as floats
  // (so that values equal PCL's reading of them), the rest as doubles.
  const char* parse(const char* q, const char* e, std::size_t k) {
    const char* start = q;
    if (*q == '+') ++q;  // from_chars takes no leading '+'
    double v = 0.0;
    std::from_chars_result r{q, std::errc::invalid_argument};
    if (L_.properties[k].type == PlyType::Float32) {
      float f = 0.0f;
      r = std::from_chars(q, e, f);
      v = f;
      if (r.ec == std::errc::result_out_of_range) {
        r = std::from_chars(q, e, v);  // under- or overflows a float: what the double rounds to
        v = static_cast<float>(v);
      }
    } else {
      r = std::from_chars(q, e, v);
    }
    if (r.ec != std::errc() || (r.ptr < e && !isSpaceTabOrReturn(*r.ptr))) {
      const char* stop = start;
      while (stop < e && !isSpaceTabOrReturn(*stop)) ++stop;
      fail("'" + printableToken(start, stop) + "' is not a number (property " +
           L_.properties[k].name + ")");
    }
    values_[k] = v;
    return r.ptr;
  }

  Gaussian gaussianOf(const GaussianFields& g) const {
    const auto at = [this](const Field& f) { return values_[f.column]; };
    return gaussianFrom3dgs(glm::dvec3(at(g.dc[0]), at(g.dc[1]), at(g.dc[2])), at(g.opacity),
                            glm::dvec3(at(g.scale[0]), at(g.scale[1]), at(g.scale[2])),
                            glm::dvec4(at(g.rot[0]), at(g.rot[1]), at(g.rot[2]), at(g.rot[3])));
  }

  std::uint8_t channel(const Field& f) const {
    const double v = values_[f.column];
    if (L_.color == ChannelKind::UInt8 || L_.color == ChannelKind::UInt16) {
      const double top = L_.color == ChannelKind::UInt8 ? 255.0 : 65535.0;
      if (!(v >= 0.0 && v <= top) || v != std::floor(v)) {
        char shown[32];
        std::snprintf(shown, sizeof shown, "%.9g", v);
        fail(L_.properties[f.column].name + " " + shown + " is not an integer in 0.." +
             std::to_string(static_cast<int>(top)));
      }
    }
    return channelTo8Bit(v, L_.color);
  }

  void line(const char* b, const char* e) {
    const char* q = b;
    while (q < e && isSpaceTabOrReturn(*q)) ++q;
    if (q == e) return;  // blank lines are not vertices
    if (vertices_ == h_.elements.front().count) {
      fail("more lines than the header's vertex count (" + std::to_string(vertices_) + "): '" +
           printableToken(q, e) + "'");
    }
    const std::size_t n = values_.size();
    for (std::size_t k = 0; k < n; ++k) {
      while (q < e && isSpaceTabOrReturn(*q)) ++q;
      if (q == e) wrongCount(q, e, k);
      q = parse(q, e, k);
    }
    while (q < e && isSpaceTabOrReturn(*q)) ++q;
    if (q != e) wrongCount(q, e, n);
    ++vertices_;
    const glm::dvec3 p(values_[L_.x.column], values_[L_.y.column], values_[L_.z.column]);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      sink_.dropNonFinite();
      return;
    }
    sink_.add(p);
    if (L_.gaussian) addGaussian(sink_, gaussianOf(*L_.gaussian));
    if (L_.color != ChannelKind::None)
      sink_.addColor(glm::u8vec3(channel(L_.red), channel(L_.green), channel(L_.blue)));
    if (L_.intensity) sink_.addIntensity(static_cast<float>(values_[L_.intensity->column]));
    if (L_.normals) {
      sink_.addNormal(
          glm::dvec3(values_[L_.nx.column], values_[L_.ny.column], values_[L_.nz.column]));
    }
  }

  const std::string& path_;
  const PlyHeader& h_;
  const VertexLayout& L_;
  Sink& sink_;
  std::vector<double> values_;
  std::uint64_t lineNo_ = 0;
  std::uint64_t vertices_ = 0;
};

template <class Sink>
void readAsciiPly(const std::string& path, const PlyHeader& h, const VertexLayout& L,
                  ReadContext& context, Sink& sink) {
  const std::uint64_t count = h.elements.front().count;
  // A vertex line holds at least "0 0 0\n": a count beyond that is not in
  // the file, and is never reserved.
  const std::uint64_t body = h.fileSize - h.dataOffset;
  const std::uint64_t fits = (body + 1) / 6;
  if (count > fits) checkPlyBody(path, h);  // counts the lines, names the truncation
  const std::uint64_t capacity = std::min(count, fits);
  const SinkAttributes a = attributesOf(L);
  sys::checkMemory(path, capacity, Sink::bytesFor(capacity, a));
  context.reader = "fast ASCII PLY";
  sink.begin(capacity, a);
  AsciiVertexParser<Sink> parser(path, h, L, sink);
  parser.run(context, "reading");
  if (parser.vertices() < count) {
    throw Error(path + ": not a valid PLY file: truncated: the header promises " +
                std::to_string(count) + " data lines (" + std::to_string(count) +
                " vertex...), the file has " + std::to_string(parser.vertices()));
  }
  if (sink.endPass(L.floatCoordinates)) {
    parser.run(context, "re-reading");
    sink.endPass(true);
  }
}

// The load report's facts of a Gaussian splat capture ("splat.*"), and a
// warning for a vertex with only some of a Gaussian's properties.
void describeGaussians(const std::string& path, const VertexLayout& L, ReadContext& context) {
  if (!L.gaussianMissing.empty()) {
    context.warn(path + ": its vertices have some of a 3D Gaussian splat's properties but not " +
                 L.gaussianMissing + ": read as plain points");
  }
  if (!L.gaussian) return;
  const int rest = L.gaussian->restCount;
  const int degree = shDegreeOf(rest);
  context.setMetadata("splat.format", "3DGS PLY");
  context.setMetadata("splat.sh_rest", std::to_string(rest));
  context.setMetadata("splat.sh_degree", degree < 0 ? "unknown" : std::to_string(degree));
  if (degree < 0) {
    context.warn(path + ": " + std::to_string(rest) +
                 " f_rest_* properties, which no spherical-harmonic degree has (0, 9, 24 or 45): "
                 "colours from f_dc_* alone, as always");
  }
}

// A compressed splat PLY (PlayCanvas's: an `element chunk` of bounds, then
// vertices of `packed_position`, `packed_rotation` ... words) holds no x y z
// a reader could take: refused with what it is.
void refuseCompressedSplats(const std::string& path, const PlyHeader& h) {
  if (h.elements.empty() || h.elements.front().name != "chunk") return;
  for (const PlyElement& e : h.elements) {
    if (e.name == "vertex" && e.find("packed_position") != nullptr) {
      throw Error(path +
                  ": a compressed Gaussian splat PLY (an element chunk, then vertices of "
                  "packed_position words), which libpbpr does not read: write it out as a 3DGS "
                  "PLY first (e.g. with splat-transform)");
    }
  }
}

}  // namespace

template <class Sink>
bool readPlyFast(const std::string& path, ReadContext& context, Sink& sink) {
  const PlyHeader h = readPlyHeader(path);
  refuseCompressedSplats(path, h);
  const std::optional<VertexLayout> layout = planVertices(h);
  if (!layout) return false;
  if (h.format == PlyHeader::Format::Ascii) {
    readAsciiPly(path, h, *layout, context, sink);
  } else {
    readBinaryPly(path, h, *layout, context, sink);
  }
  sink.dropZeroNormals();
  sink.finish(path, 0, 0);
  describeGaussians(path, *layout, context);
  return true;
}

template bool readPlyFast<CloudSink>(const std::string&, ReadContext&, CloudSink&);
template bool readPlyFast<ScanSink>(const std::string&, ReadContext&, ScanSink&);

}  // namespace pbpr::io
