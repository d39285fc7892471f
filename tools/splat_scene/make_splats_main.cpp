// pbpr_make_splats FILE.ply|FILE.splat [GAUSSIANS [SEED]]: writes the
// generated Gaussian splat scene (splat_scene.h), a 3DGS PLY or a .splat by
// the extension.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "splat_scene.h"

int main(int argc, char** argv) {
  // A first argument starting with '-' (--help) is not a file to write.
  if (argc < 2 || argc > 4 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: pbpr_make_splats FILE.ply|FILE.splat [GAUSSIANS [SEED]]\n");
    return argc >= 2 && std::string(argv[1]) == "--help" ? 0 : 2;
  }
  const std::string path = argv[1];
  pbpr::splatgen::SceneOptions options;
  if (argc > 2) options.surfaceGaussians = std::atoi(argv[2]);
  if (argc > 3) options.seed = static_cast<std::uint32_t>(std::strtoul(argv[3], nullptr, 10));
  if (options.surfaceGaussians <= 0) {
    std::fprintf(stderr, "pbpr_make_splats: GAUSSIANS must be a positive number\n");
    return 2;
  }
  options.transparentGaussians = options.surfaceGaussians / 20;
  options.floaters = 12;
  const bool splat = path.size() > 6 && path.substr(path.size() - 6) == ".splat";
  const pbpr::splatgen::Scene scene = pbpr::splatgen::makeScene(options);
  const std::string bytes =
      splat ? pbpr::splatgen::writeSplat(scene) : pbpr::splatgen::write3dgsPly(scene);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "pbpr_make_splats: cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(stderr, "%s: %zu Gaussians\n", path.c_str(), scene.gaussians.size());
  return 0;
}
