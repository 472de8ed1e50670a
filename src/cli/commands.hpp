#pragma once
// The subcommands of the dobtc executable. Each Add*Command registers its options on `app`
// and returns the function that runs it (exit status: 0 ok, 1 criterion/feasibility failure,
// 2 bad input). Only src/cli includes CLI11: the library never sees flags.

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

/// Writes `text` to `path` atomically, or to stdout if path is "-".
void WriteOutput(const std::string& path, const std::string& text);

}  // namespace dobtc::cli
