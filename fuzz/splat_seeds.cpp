#include "splat_seeds.h"

#include <cmath>
#include <cstring>

#include "splat_scene.h"

namespace pbpr::fuzz {
namespace {

splatgen::Scene tinyScene(int surface, int degree, std::uint32_t seed) {
  splatgen::SceneOptions o;
  o.surfaceGaussians = surface;
  o.transparentGaussians = 2;
  o.floaters = 1;
  o.shDegree = degree;
  o.seed = seed;
  return splatgen::makeScene(o);
}

}  // namespace

std::vector<SeedFile> splatSeeds() {
  std::vector<SeedFile> seeds;
  splatgen::PlyOptions inria;
  inria.shuffleRest = false;
  seeds.push_back({"degree0.ply", splatgen::write3dgsPly(tinyScene(16, 0, 1), inria)});
  seeds.push_back({"degree1_shuffled_rest.ply", splatgen::write3dgsPly(tinyScene(8, 1, 2))});
  seeds.push_back({"degree3.ply", splatgen::write3dgsPly(tinyScene(4, 3, 3))});
  splatgen::PlyOptions shuffled;
  shuffled.shuffleAll = true;
  shuffled.zeroNormals = false;
  seeds.push_back(
      {"shuffled_no_normals.ply", splatgen::write3dgsPly(tinyScene(12, 0, 4), shuffled)});
  splatgen::PlyOptions ascii;
  ascii.ascii = true;
  seeds.push_back({"ascii.ply", splatgen::write3dgsPly(tinyScene(6, 0, 5), ascii)});
  seeds.push_back({"scene.splat", splatgen::writeSplat(tinyScene(40, 0, 6))});
  // A record whose position is NaN, and one of a zero quaternion.
  std::string odd = splatgen::writeSplat(tinyScene(4, 0, 7));
  const float nan = std::nanf("");
  std::memcpy(&odd[0], &nan, sizeof nan);
  std::memset(&odd[32 + 28], 128, 4);
  seeds.push_back({"odd_records.splat", odd});
  return seeds;
}

std::vector<std::string> splatTokens() {
  return {"ply",
          "format",
          "binary_little_endian",
          "binary_big_endian",
          "ascii",
          "1.0",
          "element",
          "vertex",
          "property",
          "float",
          "double",
          "uchar",
          "end_header",
          "x",
          "y",
          "z",
          "nx",
          "ny",
          "nz",
          "f_dc_0",
          "f_dc_1",
          "f_dc_2",
          "f_rest_0",
          "f_rest_44",
          "opacity",
          "scale_0",
          "scale_1",
          "scale_2",
          "rot_0",
          "rot_1",
          "rot_2",
          "rot_3",
          "nan",
          "inf",
          "\x80\x80\x80\x80"};
}

}  // namespace pbpr::fuzz
