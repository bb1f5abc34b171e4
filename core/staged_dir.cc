#include "core/staged_dir.h"

#include <system_error>

#include "core/error.h"

namespace pb {

StagedDir::StagedDir(std::filesystem::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  if (std::filesystem::exists(dir_, ec) && !std::filesystem::is_empty(dir_, ec))
    throw InputError(dir_.string() + ": output folder exists and is not empty");
  staging_ = dir_.string() + ".partial";
  std::filesystem::remove_all(staging_, ec);
  std::filesystem::create_directories(staging_, ec);
  if (ec) throw InputError(staging_.string() + ": cannot create folder: " + ec.message());
}

StagedDir::~StagedDir() {
  if (published_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
}

void StagedDir::Publish() {
  std::error_code ec;
  if (std::filesystem::exists(dir_, ec)) std::filesystem::remove(dir_, ec);  // empty, checked before
  std::filesystem::rename(staging_, dir_, ec);
  if (ec) throw InputError(dir_.string() + ": cannot move the output into place: " + ec.message());
  published_ = true;
}

}  // namespace pb
