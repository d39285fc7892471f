// The library's PCL calls, forwarded to the PCL module (modules/pcl_module.h),
// which is loaded at the first of them. What needs no PCL (the options'
// checks, nothing to denoise) is answered here, without loading it.
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/point_frames.h>

#include "modules/pcl_module.h"

namespace pbpr {
namespace modules {

const PclModule& pcl() {
  return sys::module<PclModule>("pcl", kPclModuleEntry,
                                "PCL (PLY and PCD through PCL, denoising, PCL's normals)");
}

}  // namespace modules

namespace io {
RawScan readPly(const std::string& path) {
  return modules::pcl().readPly(path);
}
RawScan readPcd(const std::string& path) {
  return modules::pcl().readPcd(path);
}
}  // namespace io

TriangleMesh loadMesh(const std::string& path) {
  return modules::pcl().loadMesh(path);
}

std::vector<DenoiseStepReport> denoise(PointCloud& cloud, const DenoiseOptions& options) {
  options.validate();
  if (!options.any() || cloud.empty()) return {};
  return modules::pcl().denoise(cloud, options);
}

std::vector<glm::vec3> estimateNormalsPcl(const PointCloud& cloud, int k) {
  if (k < 3) throw UsageError("normal estimation needs k >= 3");
  return modules::pcl().estimateNormals(cloud, k);
}

}  // namespace pbpr
