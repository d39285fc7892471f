#include <pbpr/version.h>

namespace pbpr {
const char* runtimeVersion() {
  return kVersionString;
}
}  // namespace pbpr
