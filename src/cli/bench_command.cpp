#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/commands.hpp"

namespace dobtc::cli {

Command AddBenchCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("bench", "(not yet implemented)");
  return {sub, [] {
            std::cerr << "dobtc bench: not implemented yet\n";
            return 2;
          }};
}

}  // namespace dobtc::cli
