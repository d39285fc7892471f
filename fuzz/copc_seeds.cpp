// The copc target's seeds: writePointCloudCopc's files of builtin:dense
// clouds small enough to fuzz quickly, nodes small enough to make a
// hierarchy of several levels.
#include "copc_seeds.h"

#include <pbpr/copc.h>
#include <pbpr/io.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace pbpr::fuzz {
namespace {

std::string copcBytes(const PointCloud& cloud) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("pbpr-copc-seed-" + std::to_string(::getpid()) + ".copc.laz");
  CopcWriteOptions options;
  options.nodePoints = 40;
  options.leafPoints = 120;
  writePointCloudCopc(path.string(), cloud, options);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::filesystem::remove(path);
  return bytes;
}

// The root page's last entry turned into a child page that holds it: the
// same nodes, reached through two pages.
std::string withChildPage(std::string bytes) {
  std::uint64_t rootOffset = 0, rootSize = 0;
  std::memcpy(&rootOffset, &bytes[375 + 54 + 40], 8);
  std::memcpy(&rootSize, &bytes[375 + 54 + 48], 8);
  const std::size_t last = std::size_t(rootOffset + rootSize - 32);
  std::string entry = bytes.substr(last, 32);
  const std::uint64_t pageOffset = bytes.size();
  const std::int32_t pageSize = 32, child = -1;
  bytes.replace(last + 16, 8, reinterpret_cast<const char*>(&pageOffset), 8);
  bytes.replace(last + 24, 4, reinterpret_cast<const char*>(&pageSize), 4);
  bytes.replace(last + 28, 4, reinterpret_cast<const char*>(&child), 4);
  return bytes + entry;  // the child page, after the hierarchy EVLR
}

}  // namespace

std::vector<SeedFile> copcSeeds() {
  LoadOptions load;
  load.computeSamplingInterval = false;
  const PointCloud coloured = loadInputs({"builtin:dense:400"}, load);
  PointCloud plain = coloured;
  plain.colors.clear();
  const std::string seven = copcBytes(coloured);
  return {{"dense7.copc.laz", seven},
          {"dense6.copc.laz", copcBytes(plain)},
          {"child_page.copc.laz", withChildPage(seven)}};
}

}  // namespace pbpr::fuzz
