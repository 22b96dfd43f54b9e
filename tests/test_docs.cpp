// The docs users learn from must stay true to the code.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include "lever_paths.hpp"

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  pclose(pipe);
  return out;
}

TEST(Docs, ComponentReferenceMatchesTheLibrary) {
  const std::string generated = run(std::string(LEVER_BINARY) + " components");
  ASSERT_FALSE(generated.empty());
  EXPECT_EQ(read_file(std::string(LEVER_SOURCE_DIR) + "/docs/components.md"), generated)
      << "docs/components.md is stale: regenerate it with `build/lever components > docs/components.md`";
}

TEST(Docs, ReadmeStartsWithTheTwoSetupCommands) {
  const std::string readme = read_file(std::string(LEVER_SOURCE_DIR) + "/README.md");
  const std::string ci = read_file(std::string(LEVER_SOURCE_DIR) + "/.ci/run");
  const std::string test_command = "bash scripts/setup.sh && ctest --test-dir build --output-on-failure -j2";
  EXPECT_NE(readme.find(test_command), std::string::npos);
  EXPECT_NE(ci.find(test_command), std::string::npos) << ".ci/run must call the README's test command";
  EXPECT_LT(readme.find("bash scripts/setup.sh && build/lever simulate"), readme.find(test_command));
}

}  // namespace
