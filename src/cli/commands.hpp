#pragma once
// The subcommands of the dobtc executable. Each Add*Command registers its options on `app`
// and returns the function that runs it (exit status: kExitStatusHelp). Only src/cli includes CLI11: the library never sees flags.

#include <functional>
#include <string>

namespace CLI {
class App;
}

namespace dobtc::cli {

using Runner = std::function<int()>;

struct Command {
  CLI::App* app;  ///< the subcommand
  Runner run;     ///< runs it once parsed
};

Command AddSimulateCommand(CLI::App& app);
Command AddCheckCommand(CLI::App& app);
Command AddTuneCommand(CLI::App& app);
Command AddParetoCommand(CLI::App& app);
Command AddBenchCommand(CLI::App& app);

/// A CLI11 check for path options: "" when fine, else the error (an empty path is one).
std::string NonEmptyPath(const std::string& path);

/// The exit-status table, the epilog of every command's --help (README has the same table).
extern const char* const kExitStatusHelp;

/// Checks simulate's outputs before any work (atomic_file.hpp CheckOutputPath) and the
/// trajectory's size (N / stride + 1 rows) before it is allocated; InputError naming the flag.
void CheckSimulateOutputs(const std::string& json, const std::string& trajectory, long steps,
                          long stride);

/// Writes `text` to `path` (atomic_file.hpp: atomically for regular files, through for links,
/// FIFOs and devices), or to stdout if path is "-".
void WriteOutput(const std::string& path, const std::string& text);

}  // namespace dobtc::cli
