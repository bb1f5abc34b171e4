// Loading generated MJCF into MuJoCo 2.2.2 from a string (heap-allocated
// VFS, REFERENCE.md section 3). For the .cc files that use MuJoCo; MuJoCo's
// own header is not needed to include this one.
#pragma once

#include <string>

struct mjModel_;

namespace pb::sim {

// The model of `xml`; an InternalError with MuJoCo's message if it rejects
// it (the MJCF is ours). The caller owns the model (mj_deleteModel).
mjModel_* LoadMjcf(const std::string& xml, const char* file_name);

}  // namespace pb::sim
