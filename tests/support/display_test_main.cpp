// main() of the test binaries whose tests run programs in an X display: one
// Xvfb of the binary's own (VirtualDisplay) for all its tests, started before
// the first and stopped after the last, DISPLAY set to it for the programs
// they start. A server that cannot start fails the binary with the reason
// and runs no test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "display.h"

namespace pbpr::test {
namespace {

class DisplayEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    try {
      display_ = std::make_unique<VirtualDisplay>(PBPR_XVFB);
    } catch (const std::exception& e) {
      GTEST_FAIL() << "no X display for the tests: " << e.what();
    }
    // The children are X11 clients of this server alone: a Wayland session
    // of the user's is not theirs to find.
    ::setenv("DISPLAY", display_->name().c_str(), 1);
    ::unsetenv("WAYLAND_DISPLAY");
    std::cout << "X display: " << display_->name() << " (" << PBPR_XVFB << ", pid "
              << display_->pid() << ")" << std::endl;
  }

  void TearDown() override { display_.reset(); }

 private:
  std::unique_ptr<VirtualDisplay> display_;
};

}  // namespace
}  // namespace pbpr::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::AddGlobalTestEnvironment(new pbpr::test::DisplayEnvironment);
  return RUN_ALL_TESTS();
}
