// Wall time of named stages: a scope adds its duration to the stage's
// total, so a stage that runs once per frame sums over the frames.
#pragma once

#include <chrono>
#include <map>
#include <string>

namespace pb {

using StageTimes = std::map<std::string, double>;  // stage -> seconds

class ScopedStageTimer {
 public:
  ScopedStageTimer(StageTimes& times, std::string stage)
      : times_(times), stage_(std::move(stage)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStageTimer() {
    times_[stage_] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;

 private:
  StageTimes& times_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pb
