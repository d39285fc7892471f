// placeholder: being written
#include "compare.h"
namespace pbpr::cli {
void addCompareOptions(CLI::App&, CompareArgs&) {}
int runCompare(const CompareArgs&) { return 1; }
}  // namespace pbpr::cli
