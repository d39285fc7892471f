#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <filesystem>

namespace pbpr {

namespace {
constexpr std::string_view kBuiltinPrefix = "builtin:";
}

bool isBuiltinInput(const std::string& input) {
  return input.rfind(kBuiltinPrefix, 0) == 0;
}

PointCloud loadInput(const std::string& input) {
  if (isBuiltinInput(input))
    return makeBuiltin(std::string_view(input).substr(kBuiltinPrefix.size()));
  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) throw Error(input + ": no such file");
  // Scan files (PLY, PCD, XYZ, .conf) are read through PCL; that reader is
  // not part of this build yet.
  throw Error(input + ": reading scan files is not supported by this build yet; use builtin:" +
              builtinNames().front());
}

}  // namespace pbpr
