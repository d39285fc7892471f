// Context creation on the backend named by PBPR_BACKEND. CTest runs this
// binary once per backend (osmesa, egl, auto), each in its own process.
#include <gtest/gtest.h>
#include <pbpr/context.h>
#include <pbpr/display.h>
#include <pbpr/error.h>
#include <pbpr/platform/window.h>
#include <pbpr/renderer.h>

#include <cstdlib>
#include <string>
#include <thread>

#include "gl_fixture.h"

using namespace pbpr;
using pbpr::test::glContext;

TEST(Context, BackendFromEnvironmentIsTheOneCreated) {
  const char* expected = std::getenv("PBPR_EXPECT_BACKEND");
  ASSERT_NE(expected, nullptr) << "CTest sets PBPR_EXPECT_BACKEND for this test";
  EXPECT_EQ(glContext().info().backend, expected);
}

TEST(Context, IsOpenGL33CoreOrHigher) {
  const GlInfo info = glContext().info();
  EXPECT_TRUE(info.major > 3 || (info.major == 3 && info.minor >= 3)) << info.version;
  EXPECT_TRUE(info.coreProfile) << info.version;
  EXPECT_FALSE(info.renderer.empty());
  EXPECT_FALSE(info.glslVersion.empty());
}

TEST(Context, SoftwareRendererIsLlvmpipeWhereNoGpuIsExpected) {
  // On the project's machines (no GPU) every backend lands on llvmpipe; a
  // machine with a GPU sets PBPR_EXPECT_GPU=1 to skip this check.
  if (std::getenv("PBPR_EXPECT_GPU") != nullptr) GTEST_SKIP() << "PBPR_EXPECT_GPU is set";
  const GlInfo info = glContext().info();
  if (info.backend == "osmesa") {
    EXPECT_NE(info.renderer.find("llvmpipe"), std::string::npos) << info.renderer;
  } else if (info.renderer.find("llvmpipe") == std::string::npos) {
    GTEST_SKIP() << "EGL found a hardware renderer: " << info.renderer;
  }
}

TEST(Context, TwoContextsInOneProcessTakeTurns) {
  // A second context of the same backend; switching reloads the GL loader.
  ContextOptions options;
  options.backend = resolveBackend(std::nullopt);
  auto second = createContext(options);
  const GlInfo a = second->info();
  const GlInfo b = glContext().info();
  EXPECT_EQ(a.renderer, b.renderer);
  second.reset();
  EXPECT_EQ(glContext().info().renderer, b.renderer);
}

TEST(Context, ReleasedOnOneThreadItIsCurrentOnAnother) {
  // EGL refuses a context still current on another thread (EGL_BAD_ACCESS);
  // released, it moves: what the Python module's renderer does between calls.
  ContextOptions options;
  options.backend = resolveBackend(std::nullopt);
  auto context = createContext(options);
  const std::string renderer = context->info().renderer;  // current here
  context->releaseCurrent();
  std::string seen, error;
  std::thread other([&] {
    try {
      seen = context->info().renderer;
      context->releaseCurrent();
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  other.join();
  EXPECT_EQ(error, "");
  EXPECT_EQ(seen, renderer);
  EXPECT_EQ(context->info().renderer, renderer);  // and back on this thread
  context->releaseCurrent();
  context->releaseCurrent();  // twice: nothing to release, no error
  glContext().makeCurrent();
}

TEST(Context, AskingForBelow33IsAUsageError) {
  ContextOptions options;
  options.glMajor = 2;
  options.glMinor = 1;
  EXPECT_THROW(createContext(options), UsageError);
}

// The platform layer (pbpr/platform/window.h) of a headless context: no
// window, the GL entry points the loader takes, and a display texture's name.
TEST(Platform, AHeadlessContextHasNoWindow) {
  EXPECT_EQ(platform::window(glContext()), nullptr);
}

TEST(Platform, TheContextGivesItsEntryPoints) {
  EXPECT_NE(platform::getProcAddress(glContext(), "glGetString"), nullptr);
  EXPECT_NE(platform::getProcAddress(glContext(), "glDrawArrays"), nullptr);
}

TEST(Platform, ADisplayTextureIsNamedOnceUploaded) {
  DisplayTexture texture(glContext());
  EXPECT_EQ(platform::textureName(texture), 0u) << "nothing uploaded: no texture";
  texture.upload(cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30)));
  EXPECT_NE(platform::textureName(texture), 0u);
  EXPECT_EQ(texture.width(), 8);
  EXPECT_EQ(texture.height(), 6);
}
