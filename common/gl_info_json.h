#pragma once
// The GL context's description (pbpr::GlInfo) as JSON, for gl-info --json,
// the turntable manifest and the bench's machine record.

#include <pbpr/context.h>

#include <nlohmann/json.hpp>

namespace pbpr::app {

/// {"backend", "vendor", "renderer", "version", "glsl_version", "major",
/// "minor", "core_profile", "compute"}.
nlohmann::json toJson(const GlInfo& info);

}  // namespace pbpr::app
