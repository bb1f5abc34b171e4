// The schema tag of summary.json, shared by the writer (report.h) and the
// reader (compare.h).
#pragma once

namespace pb::eval {

inline constexpr const char* kSummarySchema = "prunebench.summary/1";

}  // namespace pb::eval
