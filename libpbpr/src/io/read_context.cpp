#include "io/read_context.h"

#include <cstdio>

namespace pbpr::io {

void ReadContext::report(const std::string& path, const char* stage, std::uint64_t done,
                         std::uint64_t total) const {
  bytesTotal = total;
  if (progress == nullptr || !*progress) return;
  LoadProgress p;
  p.input = path;
  p.stage = stage;
  p.bytesDone = static_cast<std::size_t>(done);
  p.bytesTotal = static_cast<std::size_t>(total);
  p.fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  p.elapsedSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  (*progress)(p);
}

void ReadContext::warn(const std::string& message) const {
  if (strict) throw strictError(message);
  if (warnings != nullptr) warnings->push_back(message);
}

Error strictError(const std::string& warning) {
  return Error(warning + " (an error under strict loading, which makes warnings errors)");
}

void ReadContext::setMetadata(const std::string& key, const std::string& value) {
  metadata[key] = value;
}

std::string exactText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string exactText(const glm::dvec3& v) {
  return exactText(v.x) + " " + exactText(v.y) + " " + exactText(v.z);
}

}  // namespace pbpr::io
