// The files of a run folder: summary.json, episodes.csv, timings.csv,
// report.md (DESIGN.md section 4). Metrics and per-episode rows depend only
// on the config and the seed; timings live in their own file and field.
#pragma once

#include <filesystem>
#include <string>

#include "core/file_io.h"
#include "eval/experiment.h"

namespace pb::eval {

inline constexpr const char* kSummarySchema = "prunebench.summary/1";

Json SummaryJson(const ExperimentConfig& config, const ExperimentResult& result);
std::string EpisodesCsv(const ExperimentResult& result);
std::string TimingsCsv(const ExperimentResult& result);
std::string ReportMarkdown(const ExperimentConfig& config, const ExperimentResult& result);
// A short table of the headline metrics for the terminal.
std::string HeadlineTable(const Metrics& metrics);

// Writes all files into `dir` (which must exist).
void WriteRunFiles(const std::filesystem::path& dir, const ExperimentConfig& config,
                   const ExperimentResult& result, const std::string& resolved_yaml);

// Version and git revision of this binary.
std::string VersionString();
std::string GitRevision();

}  // namespace pb::eval
