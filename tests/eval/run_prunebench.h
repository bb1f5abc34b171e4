// Runs the built prunebench program for black-box CLI tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace pb::cli_testing {

struct CliResult {
  int code = -1;
  std::string output;  // stdout and stderr
};

// `args` go to the shell after the program path; stderr joins stdout.
inline CliResult RunPrunebench(const std::string& args) {
  const std::string cmd = std::string(PB_BINARY_DIR) + "/prunebench " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace pb::cli_testing
