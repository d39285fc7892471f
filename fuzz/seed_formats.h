#pragma once
// Small valid files of every format the fuzz targets read, made here from
// known points (never copies of real data): the seeds libFuzzer starts
// from (make_seeds.cpp writes them into the build tree) and the scans the
// .conf target's files name. No library code: bytes only.

#include <string>
#include <vector>

namespace pbpr::fuzz {

struct SeedFile {
  std::string name;  ///< file name, with the extension its reader takes
  std::string bytes;
};

std::vector<SeedFile> plySeeds();   ///< ASCII and binary (both endians), lists, range grids
std::vector<SeedFile> pcdSeeds();   ///< ascii, binary, binary_compressed; organized; packed rgb
std::vector<SeedFile> xyzSeeds();   ///< x y z [intensity | r g b], separators, comments
std::vector<SeedFile> lasSeeds();   ///< point formats 0 to 10, LAS 1.0 to 1.4, VLRs, EVLRs
std::vector<SeedFile> ptxSeeds();   ///< one and two scans, missing returns, with and without colour
std::vector<SeedFile> objSeeds();   ///< vertices, colours, normals, faces
std::vector<SeedFile> confSeeds();  ///< bmesh lines naming confScans(), camera and mesh lines

/// The scans the .conf seeds name (a.xyz, b.ply, c.pcd, d.ptx, e.las,
/// f.obj), written beside the .conf by its fuzz target.
std::vector<SeedFile> confScans();

}  // namespace pbpr::fuzz
