// The fast PCD reader: `DATA binary` with float or double x y z, optional
// packed rgb/rgba and intensity, read in blocks into the cloud. It keeps
// what PCL's path makes of such a file (pcl_readers.cpp, fromBlob): the
// colour is the low 24 bits of the first of rgb or rgba when that field has
// 4 bytes; HEIGHT > 1 is an organized cloud whose points keep their row and
// column, and whose NaN points are empty cells, not counted as dropped.
// ascii and binary_compressed files, and x y z of other types, go to PCL.
#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "io/attribute_names.h"
#include "io/binary_values.h"
#include "io/formats/pcd/pcd_header.h"
#include "io/point_sink.h"
#include "io/read_context.h"
#include "sys/block_file.h"
#include "sys/memory.h"

namespace pbpr::io {
namespace {

std::optional<ValueType> valueType(const PcdField& f) {
  if (f.type == 'F') {
    if (f.size == 4) return ValueType::Float32;
    if (f.size == 8) return ValueType::Float64;
    return std::nullopt;
  }
  const bool u = f.type == 'U';
  switch (f.size) {
    case 1: return u ? ValueType::UInt8 : ValueType::Int8;
    case 2: return u ? ValueType::UInt16 : ValueType::Int16;
    case 4: return u ? ValueType::UInt32 : ValueType::Int32;
    case 8: return u ? ValueType::UInt64 : ValueType::Int64;
    default: return std::nullopt;
  }
}

struct Field {
  std::uint64_t offset = 0;
  ValueType type = ValueType::Float32;
};

struct PcdLayout {
  Field x, y, z;
  std::optional<std::uint64_t> rgbOffset;    ///< a packed 0x00RRGGBB word
  ChannelKind channels = ChannelKind::None;  ///< colour as three fields (no packed word)
  Field red, green, blue;
  std::optional<Field> intensity;
  std::optional<Field> normal[3];  ///< normal_x, normal_y, normal_z: all or none
  std::uint64_t stride = 0;
  bool floatCoordinates = false;
  bool organized = false;
};

std::optional<PcdLayout> planPoints(const PcdHeader& h) {
  if (h.data != "binary" || h.pointSize == 0 || h.pointSize > (std::uint64_t(1) << 20))
    return std::nullopt;
  PcdLayout L;
  L.stride = h.pointSize;
  L.organized = h.height > 1;
  if (L.organized && (h.width > 0x7fffffff || h.height > 0x7fffffff)) return std::nullopt;
  Field* coords[3] = {&L.x, &L.y, &L.z};
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const PcdField* f = h.find(axes[k]);
    if (f == nullptr || f->type != 'F' || f->count != 1) return std::nullopt;
    const auto t = valueType(*f);
    if (!t) return std::nullopt;
    *coords[k] = Field{f->offset, *t};
  }
  L.floatCoordinates = L.x.type == ValueType::Float32 && L.y.type == ValueType::Float32 &&
                       L.z.type == ValueType::Float32;
  const auto find = [&h](const char* name) { return h.find(name); };
  const PcdField* rgb = names::firstOf(names::kPackedColor, find);
  if (rgb != nullptr && rgb->size == 4) L.rgbOffset = rgb->offset;
  if (rgb == nullptr) {
    if (const auto c = names::firstFamily(names::kColorChannels, find)) {
      const auto t = valueType(*(*c)[0]);
      if (!t) return std::nullopt;
      for (const PcdField* f : *c) {
        if (f->count != 1 || valueType(*f) != t) return std::nullopt;
      }
      L.channels = channelKindOf(*t);
      if (L.channels == ChannelKind::None) return std::nullopt;
      L.red = Field{(*c)[0]->offset, *t};
      L.green = Field{(*c)[1]->offset, *t};
      L.blue = Field{(*c)[2]->offset, *t};
    }
  }
  if (const PcdField* in = names::firstOf(names::kIntensity, find)) {
    const auto t = valueType(*in);
    if (!t) return std::nullopt;
    L.intensity = Field{in->offset, *t};
  }
  if (const auto n = names::firstFamily(names::kNormals, find)) {
    for (int k = 0; k < 3; ++k) {
      const auto t = valueType(*(*n)[k]);
      if (!t) return std::nullopt;
      L.normal[k] = Field{(*n)[k]->offset, *t};
    }
  }
  return L;
}

template <class Sink>
void decode(const char* data, std::uint64_t first, std::size_t count, std::uint64_t width,
            const PcdLayout& L, Sink& sink) {
  for (std::size_t k = 0; k < count; ++k) {
    const char* v = data + k * L.stride;
    const glm::dvec3 p = loadVec3<false>(v, L.x, L.y, L.z);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      // In an organized cloud NaN marks an empty grid cell, not a bad point.
      if (!L.organized) sink.dropNonFinite();
      continue;
    }
    sink.add(p);
    if (L.rgbOffset) {
      sink.addColor(loadPackedColor(v + *L.rgbOffset));
    } else if (L.channels != ChannelKind::None) {
      sink.addColor(loadChannels<false>(v, L.red, L.green, L.blue, L.channels));
    }
    if (L.intensity) {
      sink.addIntensity(
          static_cast<float>(loadAsDouble<false>(v + L.intensity->offset, L.intensity->type)));
    }
    if (L.normal[0]) sink.addNormal(loadVec3<false>(v, *L.normal[0], *L.normal[1], *L.normal[2]));
    if (L.organized) {
      const std::uint64_t i = first + k;
      sink.addCell(static_cast<std::int32_t>(i / width), static_cast<std::int32_t>(i % width));
    }
  }
}

template <class Sink>
void readPass(const std::string& path, const PcdHeader& h, const PcdLayout& L,
              const ReadContext& context, Sink& sink, const char* stage) {
  static_assert(!kHostBigEndian, "binary PCD is the writer's byte order: little endian here");
  const std::uint64_t total = h.dataOffset + h.points * L.stride;
  const std::uint64_t perBlock = std::max<std::uint64_t>(1, sys::kReadBlockBytes / L.stride);
  sys::BlockBuffer block(static_cast<std::size_t>(std::min(h.points, perBlock) * L.stride));
  sys::BlockFile file(path, h.dataOffset);
  context.report(path, stage, h.dataOffset, total);
  for (std::uint64_t done = 0; done < h.points;) {
    const std::size_t n = static_cast<std::size_t>(std::min(perBlock, h.points - done));
    file.readExactly(block.data(), n * L.stride);
    decode(block.data(), done, n, h.width, L, sink);
    done += n;
    context.report(path, stage, h.dataOffset + done * L.stride, total);
  }
}

}  // namespace

template <class Sink>
bool readPcdFast(const std::string& path, ReadContext& context, Sink& sink) {
  // Every check of PCL's path: truncation, a text body, trailing data.
  const PcdHeader h = checkPcdFile(path);
  const std::optional<PcdLayout> layout = planPoints(h);
  if (!layout) return false;
  const PcdLayout& L = *layout;
  SinkAttributes a;
  a.color = L.rgbOffset.has_value() || L.channels != ChannelKind::None;
  a.intensity = L.intensity.has_value();
  a.normals = L.normal[0].has_value();
  a.grid = L.organized;
  sys::checkMemory(path, h.points, Sink::bytesFor(h.points, a));
  context.reader = "fast binary PCD";
  sink.begin(h.points, a);
  readPass(path, h, L, context, sink, "reading");
  if (sink.endPass(L.floatCoordinates)) {
    readPass(path, h, L, context, sink, "re-reading");
    sink.endPass(true);
  }
  sink.finish(path, L.organized ? static_cast<int>(h.width) : 0,
              L.organized ? static_cast<int>(h.height) : 0);
  return true;
}

template bool readPcdFast<CloudSink>(const std::string&, ReadContext&, CloudSink&);
template bool readPcdFast<ScanSink>(const std::string&, ReadContext&, ScanSink&);

}  // namespace pbpr::io
