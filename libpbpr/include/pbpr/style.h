#pragma once
// Styles: every pipeline and style setting as a JSON preset (nlohmann), a
// few named built-in styles, loading from a file, `key=value` overrides.
// The format pbpr-batch, its turntables and the viewer share.

#include <pbpr/camera.h>
#include <pbpr/eibpr.h>
#include <pbpr/painterly.h>

#include <optional>
#include <string>
#include <vector>

namespace pbpr {

struct Style {
  std::string name = "default";
  EibprSettings eibpr;          ///< pass one (width/height live here too)
  PainterlySettings painterly;  ///< pass two and post
  std::optional<Camera> camera; ///< optional fixed camera
  bool hasSize = false;         ///< the preset sets eibpr.width/height
};

/// Names of the built-in styles (e.g. impasto, watercolour, pointillist).
std::vector<std::string> builtinStyleNames();

/// A built-in style by name, or a JSON file by path; throws UsageError for
/// an unknown name that is not a file, pbpr::Error naming the file (and what
/// is wrong: not JSON, an unknown key, a value of the wrong type or range).
Style loadStyle(const std::string& nameOrPath);

/// Applies "key=value" overrides, keys as in the JSON with dots between
/// levels (e.g. "painterly.stroke_size=20", "eibpr.normals=average",
/// "painterly.post.saturation=1.3"); throws UsageError naming the key.
void applyOverrides(Style& style, const std::vector<std::string>& overrides);

/// The style as JSON text (every key, so a saved preset documents itself).
std::string toJson(const Style& style);
/// Parses JSON text; `source` names it in errors.
Style styleFromJson(const std::string& text, const std::string& source);

}  // namespace pbpr
