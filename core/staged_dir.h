// An output folder that appears complete or not at all: files are written
// into DIR.partial, which is renamed to DIR by Publish(). If Publish() is
// never reached (an exception), the destructor removes DIR.partial.
#pragma once

#include <filesystem>

namespace pb {

class StagedDir {
 public:
  // InputError naming `dir` when it exists and is not empty; clears a stale
  // DIR.partial left by an earlier crash.
  explicit StagedDir(std::filesystem::path dir);
  ~StagedDir();
  StagedDir(const StagedDir&) = delete;
  StagedDir& operator=(const StagedDir&) = delete;

  // Where to write while staging.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return dir_; }
  // Moves the staged folder to its final name.
  void Publish();

 private:
  std::filesystem::path dir_;
  std::filesystem::path staging_;
  bool published_ = false;
};

}  // namespace pb
