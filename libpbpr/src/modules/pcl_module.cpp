// The PCL module's entry (modules/pcl_module.h): its table. Built into
// libpbpr_pcl.so with pcl_readers.cpp and pcl_denoise.cpp.
#include <pbpr/version.h>

#include "modules/pcl_module.h"

extern "C" const void* pbpr_pcl_module() {
  static const pbpr::modules::PclModule table{
      {pbpr::kVersionString}, &pbpr::io::readPlyWithPcl, &pbpr::io::readPcdWithPcl,
      &pbpr::loadMeshWithPcl, &pbpr::denoiseWithPcl,     &pbpr::estimateNormalsWithPcl};
  return &table;
}
