// README.md's first C++ example, as the README prints it from the include
// on (run_consumer_test.cmake checks that the README holds this text, then
// builds and runs it against the installed package).
#include <pbpr/render.h>

int main() {
  const cv::Mat image = pbpr::render("../shared/data/bunny_scans/bun.conf", "impasto", 800, 600);
  pbpr::writeImage("bunny.png", image);
}
