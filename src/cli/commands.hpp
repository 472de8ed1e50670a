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

}  // namespace dobtc::cli
