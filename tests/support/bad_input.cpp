#include "bad_input.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace pbpr::test {

void expectCleanFailure(const BadInput& c, const ProcessResult& r) {
  EXPECT_FALSE(r.timedOut) << c.what << ": hung";
  EXPECT_EQ(r.signal, 0) << c.what << ": killed by signal " << r.signal << "\n" << r.err;
  EXPECT_EQ(r.exitCode, 1) << c.what << "\nstderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << c.what << ": stdout should stay empty: " << r.out;
  const std::string file = std::filesystem::path(c.path).filename().string();
  EXPECT_NE(r.err.find(file), std::string::npos)
      << c.what << ": the error should name " << file << ": " << r.err;
  if (!c.mustMention.empty()) {
    EXPECT_NE(r.err.find(c.mustMention), std::string::npos)
        << c.what << ": expected '" << c.mustMention << "' in: " << r.err;
  }
}

void expectEachRefusedByInfo(const std::string& batch, const std::vector<BadInput>& inputs) {
  for (const BadInput& c : inputs) {
    SCOPED_TRACE(c.what);
    expectCleanFailure(c, runProcess({batch, "info", c.path}, {}, 60.0));
  }
}

std::string floatBytes(std::initializer_list<float> values) {
  std::string s;
  for (float f : values) s.append(reinterpret_cast<const char*>(&f), sizeof f);
  return s;
}

}  // namespace pbpr::test
