// pbpr-viewer: the interactive viewer. For now a GLFW window with a GL 3.3
// core context that opens, clears and closes; the Dear ImGui tuning panels
// come with the viewer issue.
//
//   pbpr-viewer [--frames N] [--width W] [--height H]
//
// --frames N draws N frames and exits 0 (scripted runs, tests under xvfb-run);
// without it the window stays until it is closed or Escape is pressed.

#include <GLFW/glfw3.h>
#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/version.h>

#include <CLI/CLI.hpp>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"pbpr-viewer: interactive point-based painterly rendering (libpbpr)", "pbpr-viewer"};
  app.set_version_flag("--version", std::string("pbpr-viewer ") + pbpr::kVersionString +
                                        " (libpbpr " + pbpr::runtimeVersion() + ")");
  int frames = 0;
  int width = 1024;
  int height = 768;
  app.add_option("--frames", frames,
                 "Draw this many frames, then exit (0: until the window closes)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--width", width, "Window width")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  app.add_option("--height", height, "Window height")
      ->check(CLI::Range(1, 16384))
      ->capture_default_str();
  app.footer("Exit codes: 0 success, 1 runtime error (e.g. no display), 2 usage error.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "pbpr-viewer: " << e.what() << " (run 'pbpr-viewer --help' for usage)\n";
    return 2;
  }

  try {
    pbpr::ContextOptions options;
    options.backend = pbpr::Backend::Glfw;
    options.windowWidth = width;
    options.windowHeight = height;
    options.windowTitle = std::string("pbpr-viewer ") + pbpr::kVersionString;
    auto context = pbpr::createContext(options);
    GLFWwindow* window = context->window();
    const pbpr::GlInfo info = context->info();
    std::cerr << "pbpr-viewer: " << info.renderer << ", OpenGL " << info.version << "\n";
    glfwSwapInterval(1);
    for (int frame = 0; !glfwWindowShouldClose(window) && (frames == 0 || frame < frames);
         ++frame) {
      glfwPollEvents();
      if (glfwGetKey(window, GLFW_KEY_ESCAPE) == GLFW_PRESS)
        glfwSetWindowShouldClose(window, GLFW_TRUE);
      context->clearDefaultFramebuffer(0.16f, 0.17f, 0.20f);
      glfwSwapBuffers(window);
    }
    return 0;
  } catch (const pbpr::UsageError& e) {
    std::cerr << "pbpr-viewer: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pbpr-viewer: " << e.what() << "\n";
    return 1;
  }
}
