#pragma once
// The PCL module, libpbpr_pcl.so (sys/module.h): what needs PCL's io,
// filters, surface and features libraries (VTK and ~60 others behind them).
// The library's functions of the same names (pcl_calls.cpp) load it at their
// first call and forward to it; its kd-tree work (the sampling interval, the
// point frames) stays in libpbpr, whose pcl_common and pcl_kdtree are cheap
// to load.

#include <pbpr/denoise.h>
#include <pbpr/io.h>
#include <pbpr/point_cloud.h>

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "io/raw_scan.h"
#include "sys/module.h"

namespace pbpr::modules {

/// The module's table.
struct PclModule {
  sys::ModuleHeader header;
  io::RawScan (*readPly)(const std::string& path);
  io::RawScan (*readPcd)(const std::string& path);
  TriangleMesh (*loadMesh)(const std::string& path);
  std::vector<DenoiseStepReport> (*denoise)(PointCloud& cloud, const DenoiseOptions& options);
  std::vector<glm::vec3> (*estimateNormals)(const PointCloud& cloud, int k);
};

/// The name of the C function that returns the table.
inline constexpr const char* kPclModuleEntry = "pbpr_pcl_module";

/// The loaded module (loads it at the first call; throws pbpr::Error when it
/// cannot be loaded).
const PclModule& pcl();

}  // namespace pbpr::modules

// The module's side: the functions its table holds, under names of their
// own (a module function named like the library's would bind to the
// library's forwarder, which is first in the process's symbol scope).
namespace pbpr::io {
RawScan readPlyWithPcl(const std::string& path);
RawScan readPcdWithPcl(const std::string& path);
}  // namespace pbpr::io

namespace pbpr {
TriangleMesh loadMeshWithPcl(const std::string& path);
std::vector<DenoiseStepReport> denoiseWithPcl(PointCloud& cloud, const DenoiseOptions& options);
std::vector<glm::vec3> estimateNormalsWithPcl(const PointCloud& cloud, int k);
}  // namespace pbpr
