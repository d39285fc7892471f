// main() of the GL test binaries: GL error checks on, the context's
// renderer and version printed before the first test.
#include <gtest/gtest.h>
#include <pbpr/renderer.h>

#include <iostream>
#include <memory>

#include "gl_fixture.h"

namespace pbpr::test {

Context& glContext() {
  static std::unique_ptr<Context> context = [] {
    ContextOptions options;
    options.backend = resolveBackend(std::nullopt);
    return createContext(options);
  }();
  context->makeCurrent();
  return *context;
}

namespace {
class GlEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    setGlErrorChecks(true);
    const GlInfo info = glContext().info();
    std::cout << "GL backend: " << info.backend << "\nGL_RENDERER: " << info.renderer
              << "\nGL_VERSION: " << info.version << std::endl;
  }
};
}  // namespace

}  // namespace pbpr::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new pbpr::test::GlEnvironment);
  return RUN_ALL_TESTS();
}
