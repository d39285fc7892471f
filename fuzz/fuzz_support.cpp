#include <pbpr/io.h>
#include <pbpr/style.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "fuzz_target.h"

namespace pbpr::fuzz {
namespace fs = std::filesystem;
namespace {

std::string scratchBase() {
  if (const char* dir = std::getenv("PBPR_FUZZ_SCRATCH"); dir != nullptr && *dir != '\0') {
    std::error_code ec;
    fs::create_directories(dir, ec);
    return dir;
  }
  if (::access("/dev/shm", W_OK) == 0) return "/dev/shm";
  const char* tmp = std::getenv("TMPDIR");
  return tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
}

// The folder, removed with what is left in it when the process ends
// normally (a crash leaves it: libFuzzer exits without destructors).
struct Scratch {
  std::string dir;
  Scratch() {
    std::string pattern = scratchBase() + "/pbpr-fuzz-XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) {
      std::perror(("pbpr fuzz: cannot make a scratch folder " + pattern).c_str());
      std::abort();
    }
    dir = buf.data();
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

}  // namespace

const std::string& scratchDir() {
  static const Scratch scratch;
  return scratch.dir;
}

void writeFileOrDie(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "pbpr fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

ScratchFile::ScratchFile(const std::string& name, const std::uint8_t* data, std::size_t size)
    : path_(scratchDir() + "/" + name) {
  writeFileOrDie(path_, std::string(reinterpret_cast<const char*>(data), size));
}

ScratchFile::~ScratchFile() {
  std::error_code ec;
  fs::remove(path_, ec);
}

void loadExpectingOnlyErrors(const std::string& path) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  expectOnlyErrors("loadInputs", [&] {
    LoadReport report;
    const PointCloud cloud = loadInputs({path}, options, &report);
    (void)cloud;
  });
}

void checkRoundTrip(const Style& style, const char* what) {
  const std::string once = toJson(style);
  std::string twice;
  try {
    twice = toJson(styleFromJson(once, "the written style"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbpr fuzz: %s accepted a style whose JSON does not read back: %s\n%s\n",
                 what, e.what(), once.c_str());
    std::abort();
  }
  if (twice != once) {
    std::fprintf(stderr,
                 "pbpr fuzz: %s accepted a style that does not survive toJson and styleFromJson:\n"
                 "written:\n%s\nread back and written again:\n%s\n",
                 what, once.c_str(), twice.c_str());
    std::abort();
  }
}

void noteError(const char* message) {
  static const bool verbose = [] {
    const char* v = std::getenv("PBPR_FUZZ_VERBOSE");
    return v != nullptr && std::string(v) == "1";
  }();
  if (verbose) std::fprintf(stderr, "  error: %s\n", message);
}

void abortOnForeignException(const char* what, const char* message) {
  std::fprintf(stderr,
               "pbpr fuzz: %s threw an exception that is not a pbpr::Error: %s\n"
               "(the library must report a bad input as pbpr::Error, naming the file)\n",
               what, message);
  std::abort();
}

}  // namespace pbpr::fuzz
