#include "laz_seeds.h"

#include <cstdint>
#include <cstring>
#include <string>

#include "laz_bytes.h"

namespace pbpr::fuzz {
namespace {

std::uint64_t pointsOf(const std::string& las) {
  std::uint32_t legacy = 0;
  std::memcpy(&legacy, las.data() + 107, 4);
  std::uint64_t count64 = 0;
  if (las[25] >= 4) std::memcpy(&count64, las.data() + 247, 8);
  return count64 != 0 ? count64 : legacy;
}

std::string withLazName(const std::string& name) {
  return name.substr(0, name.rfind('.')) + ".laz";
}

}  // namespace

std::vector<SeedFile> lazSeeds() {
  std::vector<SeedFile> seeds;
  for (const SeedFile& las : lasSeeds()) {
    test::LazSpec spec;
    spec.chunkSize = 3;  // several chunks of a few points: the parallel path
    seeds.push_back({withLazName(las.name), test::lazFromLas(las.bytes, spec)});
  }
  const std::string format3 = lasSeeds()[3].bytes;
  const std::uint64_t points = pointsOf(format3);
  test::LazSpec variable;
  variable.chunkSize = 0xFFFFFFFFu;
  variable.variableChunks = {1, static_cast<std::uint32_t>(points - 1)};
  seeds.push_back({"variable_chunks.laz", test::lazFromLas(format3, variable)});
  test::LazSpec atEnd;
  atEnd.chunkSize = 4;
  atEnd.tableOffsetAtEnd = true;
  seeds.push_back({"table_offset_at_end.laz", test::lazFromLas(format3, atEnd)});
  test::LazSpec v1;
  v1.point10Version = 1;
  v1.chunkSize = 5;
  seeds.push_back({"point10_v1.laz", test::lazFromLas(format3, v1)});
  return seeds;
}

std::vector<std::string> lazTokens() {
  return {"LASF",
          "laszip encoded",
          "\xbc\x56",
          "\xff\xff\xff\xff",
          std::string("\x06\x00\x14\x00\x02\x00", 6),
          std::string("\x0a\x00\x1e\x00\x03\x00", 6)};
}

}  // namespace pbpr::fuzz
