#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/commands.hpp"

namespace dobtc::cli {

Command AddTuneCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("tune", "(not yet implemented)");
  return {sub, [] {
            std::cerr << "dobtc tune: not implemented yet\n";
            return 2;
          }};
}

}  // namespace dobtc::cli
