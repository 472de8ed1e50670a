#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/commands.hpp"

namespace dobtc::cli {

Command AddCheckCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("check", "(not yet implemented)");
  return {sub, [] {
            std::cerr << "dobtc check: not implemented yet\n";
            return 2;
          }};
}

}  // namespace dobtc::cli
