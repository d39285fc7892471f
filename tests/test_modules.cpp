// The library's modules (libpbpr/src/sys/module.h): what a process loads,
// seen through the dynamic loader's own log (LD_DEBUG=files), and the error
// when a module is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "image_compare.h"
#include "run_process.h"

using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
namespace fs = std::filesystem;

namespace {

// pbpr-batch with the loader's log of every object it loads on stderr.
ProcessResult batchLoading(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {PBPR_BATCH_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  return runProcess(argv, {{"LD_DEBUG", "files"}});
}

// Whether the log names a file `library`... loaded, by its name or its path.
bool loads(const ProcessResult& r, const std::string& library) {
  for (std::size_t at = r.err.find("file="); at != std::string::npos;
       at = r.err.find("file=", at + 1)) {
    const std::size_t end = r.err.find_first_of(" \n", at);
    const std::string file = r.err.substr(at + 5, end == std::string::npos ? end : end - at - 5);
    const std::size_t slash = file.rfind('/');
    if (file.compare(slash == std::string::npos ? 0 : slash + 1, library.size(), library) == 0)
      return true;
  }
  return false;
}

// The libraries behind the modules and OSMesa: none loads in a process
// that does not use them.
const std::vector<std::string> kHeavy = {
    "libpbpr_codecs.so", "libopencv_imgcodecs", "libopencv_videoio", "libgdal",
    "libpbpr_pcl.so",    "libpcl_io",           "libpcl_features",   "libvtk",
    "libOSMesa"};

// The instrumented trees link the modules' libraries into libpbpr
// (libpbpr/CMakeLists.txt says why): what loads at the start is not what
// these tests look for there.
#define PBPR_SKIP_WHEN_PRELINKED()                                                      \
  if (PBPR_MODULES_PRELINKED)                                                           \
  GTEST_SKIP() << "this tree links the modules' libraries into libpbpr (a sanitizer's " \
                  "tree)"

}  // namespace

TEST(Modules, AProcessThatReadsNoFileThroughPclAndWritesNoImageLoadsNone) {
  PBPR_SKIP_WHEN_PRELINKED();
  const ProcessResult r = batchLoading({"info", "builtin:sphere"});
  ASSERT_EQ(r.exitCode, 0) << r.err.substr(r.err.size() > 4000 ? r.err.size() - 4000 : 0);
  ASSERT_TRUE(loads(r, "libpbpr.so")) << "LD_DEBUG gave no log of the objects loaded";
  for (const std::string& heavy : kHeavy) EXPECT_FALSE(loads(r, heavy)) << heavy << " was loaded";
}

TEST(Modules, AUsageErrorLoadsNone) {
  PBPR_SKIP_WHEN_PRELINKED();
  const ProcessResult r = batchLoading({"render", "builtin:sphere", "-o", "x.png", "--width", "0"});
  EXPECT_EQ(r.exitCode, 2);
  for (const std::string& heavy : kHeavy) EXPECT_FALSE(loads(r, heavy)) << heavy << " was loaded";
}

TEST(Modules, WritingAnImageLoadsTheCodecsModuleAndRenderingWithEglNoOsMesa) {
  PBPR_SKIP_WHEN_PRELINKED();
  const std::string png = pbpr::test::outputPath("modules_render.png");
  const ProcessResult r = batchLoading({"render", "builtin:sphere", "-o", png, "--width", "48",
                                        "--height", "48", "--backend", "egl"});
  ASSERT_EQ(r.exitCode, 0) << r.err.substr(r.err.size() > 4000 ? r.err.size() - 4000 : 0);
  EXPECT_TRUE(fs::exists(png));
  EXPECT_TRUE(loads(r, "libpbpr_codecs.so"));
  EXPECT_TRUE(loads(r, "libopencv_imgcodecs"));
  EXPECT_FALSE(loads(r, "libpbpr_pcl.so"));
  EXPECT_FALSE(loads(r, "libOSMesa"));
}

TEST(Modules, DenoisingLoadsThePclModuleAndOsMesaLoadsForItsContext) {
  PBPR_SKIP_WHEN_PRELINKED();
  const ProcessResult denoised = batchLoading({"info", "builtin:sphere", "--denoise", "sor"});
  ASSERT_EQ(denoised.exitCode, 0) << denoised.err.substr(0, 2000);
  EXPECT_TRUE(loads(denoised, "libpbpr_pcl.so"));
  EXPECT_TRUE(loads(denoised, "libpcl_filters"));
  const ProcessResult osmesa = batchLoading({"gl-info", "--backend", "osmesa"});
  ASSERT_EQ(osmesa.exitCode, 0) << osmesa.err.substr(0, 2000);
  EXPECT_TRUE(loads(osmesa, "libOSMesa"));
}

TEST(Modules, AMissingModuleIsAnErrorNamingItsFileAndNoImageIsWritten) {
  // The library alone in a folder, without its pbpr/ beside it, found
  // first through LD_LIBRARY_PATH.
  const fs::path dir = pbpr::test::outputPath("modules_library_alone");
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(PBPR_LIBRARY_FILE, dir / PBPR_LIBRARY_SONAME);
  const std::string png = (dir / "out.png").string();
  const ProcessResult r = runProcess(
      {PBPR_BATCH_EXE, "render", "builtin:sphere", "-o", png, "--width", "32", "--height", "32"},
      {{"LD_LIBRARY_PATH", dir.string()}});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find((dir / "pbpr" / "libpbpr_codecs.so").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
  const ProcessResult info =
      runProcess({PBPR_BATCH_EXE, "info", "builtin:sphere"}, {{"LD_LIBRARY_PATH", dir.string()}});
  EXPECT_EQ(info.exitCode, 0) << "what needs no module still works: " << info.err;
}
