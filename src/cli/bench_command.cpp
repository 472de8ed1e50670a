// dobtc bench [--quick] [--out DIR] [--problems DIR] [--sections LIST] [--gnuplot PATH]
// (SPEC 9, issue 5). Parses the flags and runs the library's RunBenchmarkReport.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "dobtc/report.hpp"

namespace dobtc::cli {
namespace {

struct BenchArgs {
  bool quick = false;
  std::string out, problems = "problems", gnuplot = "gnuplot";
  std::vector<int> sections;
};

int RunBench(const BenchArgs& a) {
  BenchOptions opt;
  opt.quick = a.quick;
  opt.out_dir = !a.out.empty() ? a.out : (a.quick ? "results/bench-quick" : "results/paper-benchmark");
  opt.problems_dir = a.problems;
  opt.gnuplot = a.gnuplot;
  if (!a.sections.empty()) opt.sections = a.sections;
  std::string cmd = "dobtc bench";
  if (a.quick) cmd += " --quick";
  cmd += " --out " + opt.out_dir;
  if (a.problems != "problems") cmd += " --problems " + a.problems;
  if (!a.sections.empty()) {
    cmd += " --sections ";
    for (std::size_t i = 0; i < a.sections.size(); ++i)
      cmd += (i ? "," : "") + std::to_string(a.sections[i]);
  }
  opt.command_line = cmd;
  const BenchResult r = RunBenchmarkReport(opt);
  std::cerr << "dobtc bench: wrote " << r.report_path << " in " << static_cast<long>(r.wall_time)
            << " s\n";
  if (!r.missing_plots.empty()) {
    std::cerr << "dobtc bench: " << r.missing_plots.size()
              << " plot(s) not rendered: " << r.gnuplot_problem << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

Command AddBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand(
      "bench", "The benchmark report: DIR/report.md with tables, gnuplot PNG plots and raw data.\n" +
                   BenchHelp());
  sub->add_flag("--quick", a->quick, "smoke-sized run (under 2 minutes), see above");
  sub->add_option("--out", a->out,
                  "output directory (default results/paper-benchmark, or results/bench-quick "
                  "with --quick)");
  sub->add_option("--problems", a->problems, "directory with paper/ and robust/ problem files")
      ->capture_default_str();
  sub->add_option("--sections", a->sections,
                  "run only these sections (e.g. 1,2); the others are marked skipped")
      ->delimiter(',')
      ->check(CLI::Range(1, 8));
  sub->add_option("--gnuplot", a->gnuplot, "the gnuplot executable")->capture_default_str();
  return {sub, [a] { return RunBench(*a); }};
}

}  // namespace dobtc::cli
