#include "core/file_io.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"

namespace pb {
namespace {

TEST(FileIo, AtomicWriteLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "pb_file_io_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  WriteFileAtomic(dir / "a.txt", "hello");
  EXPECT_EQ(ReadTextFile(dir / "a.txt"), "hello");
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  EXPECT_EQ(n, 1);
}

TEST(FileIo, MalformedJsonNamesFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / "pb_bad.json";
  std::ofstream(path) << "{\n  \"a\": 1,\n  \"b\": \n}\n";
  try {
    ReadJsonFile(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string() + ":4: not valid JSON"), std::string::npos) << msg;
  }
}

TEST(FileIo, MissingFile) {
  EXPECT_THROW(ReadTextFile("/nonexistent/x.json"), InputError);
}

}  // namespace
}  // namespace pb
