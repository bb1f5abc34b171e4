// The fused cloud's PLY layout (README: cloud.ply), read back byte by byte.
#include "core/semantic_cloud.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "core/file_io.h"

namespace pb {
namespace {

TEST(SemanticPly, EveryPointCarriesItsSecondaryFlagsAfterNodeProb) {
  const auto file = std::filesystem::temp_directory_path() / "pb_semantic_cloud_test.ply";
  SemanticCloud cloud(2);
  cloud[0].p = Vec3f(0.1f, 0.2f, 0.3f);
  cloud[0].cls = ToId(SemanticClass::kNode);
  cloud[0].prob = 0.8f;
  cloud[0].node_prob = 0.8f;
  cloud[0].secondary = kSecondaryBud;
  cloud[1].cls = ToId(SemanticClass::kCane);
  cloud[1].node_prob = 0.0f;
  cloud[1].secondary = kSecondaryDry | kSecondaryWound;
  WriteSemanticPly(file, cloud);
  const std::string bytes = ReadTextFile(file);
  const std::string tail = "property float node_prob\nproperty uchar secondary\nend_header\n";
  const size_t header = bytes.find(tail);
  ASSERT_NE(header, std::string::npos) << bytes.substr(0, 300);
  const size_t body = header + tail.size();
  constexpr size_t kStride = 12 + 3 + 1 + 4 + 4 + 1;
  ASSERT_EQ(bytes.size(), body + 2 * kStride);
  float node_prob = 0;
  std::memcpy(&node_prob, bytes.data() + body + 20, 4);
  EXPECT_EQ(node_prob, 0.8f);
  EXPECT_EQ(uint8_t(bytes[body + 15]), ToId(SemanticClass::kNode));
  EXPECT_EQ(uint8_t(bytes[body + 24]), kSecondaryBud);
  EXPECT_EQ(uint8_t(bytes[body + kStride + 24]), kSecondaryDry | kSecondaryWound);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace pb
