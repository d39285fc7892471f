#pragma once
// A file written under a temporary name beside its target and renamed into
// place once complete: readers see the whole file or none, and a failed or
// interrupted write leaves no half-written output behind.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

namespace pbpr::sys {

class TemporaryFile {
 public:
  explicit TemporaryFile(const std::filesystem::path& target) {
    std::random_device entropy;  // unique among processes sharing the folder
    const std::filesystem::path dir =
        target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    path_ = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                   std::to_string(entropy()));
  }
  ~TemporaryFile() {
    if (file_ != nullptr) std::fclose(file_);
    if (!renamed_) {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
    }
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  /// nullptr and errno set when it cannot be created.
  std::FILE* open() {
    file_ = std::fopen(path_.c_str(), "wb");
    return file_;
  }
  /// Closes the file; false (errno set) when the last bytes could not be written.
  bool close() {
    std::FILE* f = file_;
    file_ = nullptr;
    return std::fclose(f) == 0;
  }
  void renameTo(const std::filesystem::path& target, std::error_code& ec) {
    std::filesystem::rename(path_, target, ec);
    renamed_ = !ec;
  }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  bool renamed_ = false;
};

}  // namespace pbpr::sys
