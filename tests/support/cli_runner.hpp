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

/// Runs `sh -c script` with $DOBTC set to the executable, in `dir`; stdout and stderr captured
/// (stdout only with `stdout_only`: stderr is dropped, e.g. to parse `--json -`).
/// The exit status is -1 if the shell was killed by a signal.
inline CliResult RunShellIn(const std::string& dir, const std::string& script,
                            bool stdout_only = false) {
  const std::string cmd = std::string("cd '") + dir + "' && DOBTC='" + DOBTC_CLI_PATH +
                          "' && export DOBTC && { " + script + "\n} " +
                          (stdout_only ? "2>/dev/null" : "2>&1");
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

/// Runs the dobtc executable with `args` (shell words) from the source directory.
inline CliResult RunCli(const std::string& args) {
  return RunShellIn(DOBTC_SOURCE_DIR, "\"$DOBTC\" " + args);
}
/// The same, capturing stdout only.
inline CliResult RunCliStdout(const std::string& args) {
  return RunShellIn(DOBTC_SOURCE_DIR, "\"$DOBTC\" " + args, true);
}

}  // namespace dobtc::testing
