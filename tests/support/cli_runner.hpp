#pragma once
// Runs the dobtc executable (DOBTC_CLI_PATH) and captures its exit status and output.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace dobtc::testing {

struct CliResult {
  int status = -1;      ///< exit status
  std::string output;   ///< stdout and stderr together
};

inline CliResult RunCli(const std::string& args) {
  const std::string cmd = std::string("cd '") + DOBTC_SOURCE_DIR + "' && '" + DOBTC_CLI_PATH +
                          "' " + args + " 2>&1";
  CliResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace dobtc::testing
