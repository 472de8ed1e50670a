// dobtc: gain tuning for disturbance-observer-based sliding-mode control of a quadrotor
// (Ahmed et al., IEEE Access 2020). See README.md and SPEC.md.

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <vector>

#include "cluster_run.hpp"
#include "commands.hpp"
#include "dobtc/atomic_file.hpp"
#include "dobtc/cluster.hpp"
#include "dobtc/errors.hpp"

namespace dobtc::cli {

const char* const kExitStatusHelp =
    "Exit status (every command):\n"
    "  0    success (tune: also a run stopped by Ctrl-C, SIGTERM, SIGHUP or --time-limit\n"
    "       that found a feasible point; summary.json says \"interrupted\": true)\n"
    "  1    check: a criterion fails; simulate: a rollout diverges; tune: no feasible point\n"
    "  2    bad input or an unusable output path: one line on stderr naming the file, the\n"
    "       line and the key (or the option)\n"
    "  3    internal error (a bug, or out of memory): one line on stderr\n"
    "  4    an MPI run lost a rank (it died or was killed): rank 0 names it on one line when\n"
    "       the rank ran on its node (mpirun and srun report the dead rank's own status,\n"
    "       128+n); tune --resume DIR continues the run, with any number of ranks\n"
    "  128+n  killed by signal n before it could finish (a second Ctrl-C: 130, SIGKILL: 137);\n"
    "       tune --resume DIR continues such a run";

std::string NonEmptyPath(const std::string& path) {
  return path.empty() ? "empty path (give a file name)" : "";
}

namespace {

// OpenMP's idle team threads spin before they sleep (libgomp: GOMP_SPINCOUNT iterations, by
// default 300000). Between the tuner's batches, while the optimiser threads pick their next
// points, that spinning burns a core (measured under load: 1.04 s vs 0.53 s user CPU for the
// same 1000-evaluation run, and a longer wall time). So dobtc runs with
// OMP_WAIT_POLICY=passive (threads sleep at once) unless the user chose a policy. libgomp
// reads it when it is loaded, before main: set it and execute this program once more; if
// that fails, carry on as we are.
void PreferPassiveOpenMpWaiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (::setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
}

/// Writes `text` to stderr without allocating (the heap may be what ran out).
void WriteRaw(const char* text) {
  std::size_t n = 0;
  while (text[n] != '\0') ++n;
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, text, n);
    if (w <= 0) return;
    text += w;
    n -= static_cast<std::size_t>(w);
  }
}

/// std::terminate's last word: an exception that could not reach main's handlers (one thrown
/// inside an OpenMP region, or by a destructor while another unwinds: nlohmann's json frees
/// its tree with a std::vector, so a std::bad_alloc there ends in terminate) is still exit 3
/// with one line, not "terminate called ..." and SIGABRT. Allocates nothing.
[[noreturn]] void OnTerminate() {
  if (std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      WriteRaw("dobtc: internal error: out of memory\n");
    } catch (const std::exception& x) {
      WriteRaw("dobtc: internal error: ");
      // One line: control characters of the message become '?'.
      char buf[256];
      std::size_t k = 0;
      for (const char* c = x.what(); *c != '\0' && k + 1 < sizeof buf; ++c)
        buf[k++] = (static_cast<unsigned char>(*c) < 0x20 || *c == 0x7f) ? '?' : *c;
      buf[k] = '\0';
      WriteRaw(buf);
      WriteRaw("\n");
    } catch (...) {
      WriteRaw("dobtc: internal error: unknown exception\n");
    }
  } else {
    WriteRaw("dobtc: internal error: terminate called\n");
  }
  std::_Exit(3);
}

}  // namespace

}  // namespace dobtc::cli

namespace dobtc::cli {
namespace {

/// The run of one rank once MPI (if any) has started: parse, agree with the other ranks, then
/// rank 0 runs the command and the others serve its rollouts (cluster_run.hpp).
int RunRank(int argc, char** argv) {
  const bool root = cluster::Root();
  if (!root) QuietWorker();
  CLI::App app{
      "dobtc: disturbance-observer-based sliding-mode tracking control of a quadrotor\n"
      "(Ahmed et al., IEEE Access 2020): simulate, check stability criteria, tune gains,\n"
      "trade-off fronts (pareto), benchmark. Problems are TOML files (see problems/ and\n"
      "SPEC.md section 8).\n"
      "Exit status: 0 success, 1 a criterion fails / no feasible point, 2 bad input\n"
      "(see the table below).",
      "dobtc"};
  app.footer(kExitStatusHelp);
  app.require_subcommand(1);
  app.set_version_flag("--version", "dobtc 0.1.0");
  const std::vector<Command> commands{AddSimulateCommand(app), AddCheckCommand(app),
                                      AddTuneCommand(app), AddParetoCommand(app),
                                      AddBenchCommand(app)};
  int ranks = 0;
  for (const auto& c : commands) {
    c.app->footer(kExitStatusHelp);
    if (c.app->get_name() == "bench") continue;
    c.app->add_option("--ranks", ranks,
                      "MPI runs: the ranks this run must have, else exit 2 before any work (a\n"
                      "launch mistake: srun -n 64 dobtc ... --ranks 64); README, Clusters")
        ->check(CLI::Range(1, 1000000));
  }
  int status = -1;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    status = app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    status = app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    status = app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (root) std::cerr << "dobtc: " << InputError::OneLine(e.what()) << " (see dobtc --help)\n";
    status = 2;
  }
  if (const int verdict = AgreeOnTheRun(argc, argv, Outcome(app, status)); verdict >= 0)
    return verdict;
  if (status >= 0) return status;
  if (!root) return ServeAsWorker();
  status = 2;
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) {
        status = c.run();
        break;
      }
  } catch (const InputError& e) {
    std::cerr << "dobtc: " << e.what() << "\n";  // already one line (errors.hpp)
    status = 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "dobtc: " << InputError::OneLine(e.what()) << "\n";
    status = 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "dobtc: internal error: out of memory\n";
    status = 3;
  } catch (const std::exception& e) {
    std::cerr << "dobtc: internal error: " << InputError::OneLine(e.what()) << "\n";
    status = 3;
  }
  EndTheRun(status);
  return status;
}

}  // namespace
}  // namespace dobtc::cli

int main(int argc, char** argv) {
  std::set_terminate(dobtc::cli::OnTerminate);
  dobtc::cli::PreferPassiveOpenMpWaiting(argv);
  namespace cluster = dobtc::cluster;
  if (const std::string why = cluster::Start(&argc, &argv); !why.empty()) {
    // Every rank knows it; the one the launcher numbers 0 says it.
    if (cluster::DetectLaunch().rank == 0)
      std::cerr << "dobtc: " << dobtc::InputError::OneLine(why) << "\n";
    cluster::Stop();
    return 2;
  }
  int status = 3;
  try {
    status = dobtc::cli::RunRank(argc, argv);
  } catch (const cluster::LostRank& lost) {
    // No transfer may follow (cluster.hpp); a worker that lost rank 0 ends quietly.
    if (cluster::Root()) std::cerr << dobtc::cli::RankLostLine(lost.rank) << "\n";
    status = dobtc::cli::kRankLostStatus;
  } catch (const std::bad_alloc&) {
    std::cerr << "dobtc: internal error: out of memory\n";
    status = 3;
  } catch (const std::exception& e) {
    std::cerr << "dobtc: internal error"
              << (cluster::Root() ? std::string() : " on " + cluster::Describe(cluster::Rank()))
              << ": " << dobtc::InputError::OneLine(e.what()) << "\n";
    status = 3;
  } catch (...) {
    std::cerr << "dobtc: internal error: unknown exception\n";
    status = 3;
  }
  std::cout.flush();
  cluster::Stop();
  return status;
}
