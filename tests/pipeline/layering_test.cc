// The pipeline never sees ground truth (DESIGN.md section 1): nothing under
// pipeline/ may include a header of sim/, eval/ or plants/ other than the
// agronomy rules.
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <gtest/gtest.h>

namespace {

TEST(Layering, PipelineIncludesOnlyCoreAndAgronomy) {
  const std::filesystem::path root = std::filesystem::path(PB_SOURCE_DIR) / "pipeline";
  ASSERT_TRUE(std::filesystem::is_directory(root)) << root;
  const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string header = m[1];
      const bool forbidden = header.rfind("sim/", 0) == 0 || header.rfind("eval/", 0) == 0 ||
                             (header.rfind("plants/", 0) == 0 &&
                              header.rfind("plants/agronomy/", 0) != 0);
      EXPECT_FALSE(forbidden) << entry.path().string() << ":" << number << " includes "
                              << header;
    }
  }
  EXPECT_GE(files, 10);  // the scan really saw the pipeline's sources
}

}  // namespace
