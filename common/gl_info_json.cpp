// GlInfo as JSON (gl_info_json.h).

#include "common/gl_info_json.h"

namespace pbpr::app {

nlohmann::json toJson(const GlInfo& info) {
  return {{"backend", info.backend},
          {"vendor", info.vendor},
          {"renderer", info.renderer},
          {"version", info.version},
          {"glsl_version", info.glslVersion},
          {"major", info.major},
          {"minor", info.minor},
          {"core_profile", info.coreProfile},
          {"compute", info.hasCompute}};
}

}  // namespace pbpr::app
