#pragma once
// One problem interface for both problem kinds (issue 20): a channel problem (SPEC 8) and a
// vehicle problem (SPEC 10) behind the same operations: the baseline gains and scenarios in
// their JSON forms, simulate (metrics; a recorded trajectory as columns), check, tune and
// pareto, each returning what the CLI writes (simulate --json, check --json, summary.json,
// front.json). The Python module (python/dobtc_module.cpp) and the CLI's simulate and check
// (SimulateToFiles, CheckReport: the files and the terminal text) are written on it.
//
// Gains are given in their JSON form (the --gains file's: one channel's {delta1, delta2, K, L,
// Gamma}, or a vehicle's {"roll": {...}, ...}; channels a vehicle form leaves out keep the
// problem's), or null for the problem's own. Errors are InputErrors with the CLI's one-line
// message; the keys the CLI names by flag are named by option field here ("budget", "out").
// Thread safety: the const operations may run concurrently on one object.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dobtc/check_report.hpp"
#include "dobtc/design.hpp"
#include "dobtc/objective.hpp"
#include "dobtc/pareto.hpp"
#include "dobtc/tuner.hpp"
#include "dobtc/vehicle_problem.hpp"

namespace dobtc {

/// One recorded rollout, a column per signal: `values` holds rows x width numbers, row-major
/// (width 1 for a scalar signal, 4 for the vehicle's per-channel or per-rotor ones).
struct TrajectoryColumn {
  std::string name;
  std::size_t width = 1;
  std::vector<double> values;
};
struct Trajectory {
  std::size_t rows = 0;
  std::vector<TrajectoryColumn> columns;
};

/// Which rollout simulate records (simulate --trajectory's --scenario, --plant, --noise,
/// --stride).
struct TrajectoryRequest {
  long scenario = 0;
  long plant = 0;  ///< vehicle problems with [uncertainty] only
  long noise = 0;  ///< problems with sensors only
  long stride = 1;
};

/// What stops a search early and reports it (both optional).
struct StopCheck {
  const std::atomic<bool>* flag = nullptr;  ///< set to stop (Ctrl-C)
  std::function<std::string()> reason;      ///< the stop's name ("SIGINT (Ctrl-C)") once set
};

/// tune's options (the tune command's flags but --resume, --quiet).
struct ProblemTuneOptions {
  std::string algorithm = "pipeline";
  long budget = 3000;
  std::uint64_t seed = 1;
  double time_limit = 0;  ///< [s], 0: none
  int threads = 2;
  int holdout = -1;       ///< fresh draws for the holdout score; -1: the CLI's default
  std::string out;        ///< if not empty, the output directory (the CLI's set of files)
  std::vector<std::string> gains_from;  ///< vehicle problems: tune --gains-from
  StopCheck stop;
  std::function<void(const TuneProgress&)> progress;
};

/// pareto's options (the pareto command's flags but --switch, --quiet).
struct ProblemParetoOptions {
  std::string metric = "tv_per_s";
  int points = 8;
  long budget = 3000;
  std::uint64_t seed = 1;
  int threads = 2;
  int holdout = -1;  ///< -1: the CLI's default
  std::string out;   ///< if not empty, the output directory (the CLI's set of files)
  StopCheck stop;
  std::function<void(const ParetoProgress&)> progress;
};

/// What `dobtc simulate` writes besides its terminal text: its flags --gains, --json and
/// --trajectory with --scenario, --plant, --noise, --stride. Errors name those flags.
struct SimulateFiles {
  std::string gains;       ///< a gains file in the problem kind's form; "": the problem's gains
  std::string json;        ///< simulate --json: "" none, "-" stdout, else a file (atomically)
  std::string trajectory;  ///< the rollout `which` as CSV: "" none, "-" stdout, else a file
  TrajectoryRequest which;
};

/// What simulate or check leaves for the terminal.
struct RunOutcome {
  std::string text;  ///< the tables; "" when simulate's JSON went to stdout
  bool ok = true;    ///< simulate: no rollout diverged; check: every criterion holds
};
/// check on one problem: the terminal table, check --json's tree, and a channel problem's
/// report for check --markdown's row (CheckMarkdown; null for a vehicle problem).
struct CheckOutcome : RunOutcome {
  nlohmann::ordered_json json;
  std::shared_ptr<const CheckedProblem> channel;
};

/// The largest budget of tune and pareto (the CLI's --budget, the module's budget=): a billion
/// evaluations is decades of simulation; more is a typo.
constexpr long kMaxBudget = 1'000'000'000;

/// The most gain sets one Evaluate call takes (a batch of 10^4 channel points with 16 scenarios
/// is about 0.1 GB of metrics; more is a loop of calls).
constexpr std::size_t kMaxEvaluateBatch = 10'000;

class ProblemApi {
 public:
  virtual ~ProblemApi() = default;
  /// "channel" or "vehicle".
  virtual std::string Kind() const = 0;
  virtual std::string Name() const = 0;
  /// The file as given to OpenProblem.
  const std::string& Path() const { return path_; }
  /// The problem's gains ([gains] / [vehicle.<channel>.gains]) in the --gains form.
  virtual nlohmann::ordered_json BaselineJson() const = 0;
  /// The scenarios: a channel's {family, parameters} each, a vehicle's per-channel disturbances.
  virtual nlohmann::ordered_json ScenariosJson() const = 0;
  /// simulate --json of `gains` (null: the baseline) on every rollout.
  virtual nlohmann::ordered_json Simulate(const nlohmann::json& gains, int threads) const = 0;
  /// One rollout recorded (simulate --trajectory's columns, as numbers).
  virtual Trajectory Record(const nlohmann::json& gains, const TrajectoryRequest& which) const = 0;
  /// tune's objective (SPEC 8 [objective]; a vehicle's, SPEC 10) of each gain set in `gains`
  /// (each null: the baseline), in one batch of rollouts over `threads` threads: an array of
  /// {"gains", "cost", "feasible", "max_violation", "constraints": {name: c_i}}, the numbers
  /// the search scores the same points with (summary.json's "baseline" and "tuned" costs).
  /// Normalised against the problem's own baseline, as tune without --gains-from. At most
  /// kMaxEvaluateBatch gain sets (a batch holds every rollout's metrics).
  nlohmann::ordered_json Evaluate(const std::vector<nlohmann::json>& gains, int threads) const;
  /// check --json of `gains` (null: the baseline): CheckReport's tree.
  nlohmann::ordered_json Check(const nlohmann::json& gains, int threads) const {
    return CheckReport(gains, threads).json;
  }
  /// dobtc check on this problem: the criteria of `gains` (null: the baseline) as the terminal
  /// table, the JSON tree and (a channel problem) the markdown row's report.
  virtual CheckOutcome CheckReport(const nlohmann::json& gains, int threads) const = 0;
  /// dobtc simulate: every rollout (spread over the ranks of an MPI run: rollout_farm.hpp),
  /// `files` written (their paths and the trajectory's size checked before any work), and the
  /// metrics table. A vehicle Monte Carlo's JSON is streamed rollout by rollout: its memory is a
  /// chunk of rollouts (vehicle_runs.hpp kRolloutChunk), not all of them.
  virtual RunOutcome SimulateToFiles(const SimulateFiles& files, int threads) const = 0;
  /// A --gains file read in this kind's form (InputError naming the file), as the JSON value
  /// the operations take. A vehicle file that leaves channels out, or gives an observer another
  /// order, is not refused: a note on stderr says what then runs.
  virtual nlohmann::json ReadGainsFile(const std::string& path) const = 0;
  /// The problem file's text (what an MPI run's ranks compare: rollout_farm.hpp).
  const std::string& Text() const { return text_; }
  /// tune: summary.json's tree (and, with options.out, the CLI's files written there: gains.json
  /// if feasible, summary.json, history.csv, journal.txt). Stopped early, it returns the best
  /// point so far with "interrupted": true and "signal": options.stop.reason().
  nlohmann::ordered_json Tune(const ProblemTuneOptions& options) const;
  /// pareto on the problem's switching function: front.json's tree (and, with options.out, the
  /// CLI's files written there: front.json, front.csv, point-NN.json, front.png with its .gp
  /// and .dat; front.png only where gnuplot is). Stopped before the ladder starts, it returns
  /// null and writes nothing.
  nlohmann::ordered_json Pareto(const ProblemParetoOptions& options) const;

 protected:
  /// The design of a gains argument (null: the baseline) and its --gains form.
  virtual Design DesignOf(const nlohmann::json& gains, nlohmann::ordered_json* form) const = 0;
  /// tune's objective on this problem (normalised by the baseline), over `threads` threads.
  virtual std::unique_ptr<PointEvaluator> Objective(int threads) const = 0;

  ProblemApi(std::string path, std::string text, AnyProblem problem)
      : path_(std::move(path)), text_(std::move(text)), problem_(std::move(problem)) {}
  std::string path_, text_;
  AnyProblem problem_;
};

/// Reads a problem file of either kind (LoadAnyProblem; InputError naming file, line, key).
std::unique_ptr<ProblemApi> OpenProblem(const std::string& path);

/// pareto's size limits, checked before any work: points in 1..kMaxParetoPoints, a budget of
/// at least MinParetoBudget(points) (InputError naming `key`).
void CheckParetoPoints(int points, const std::string& key);
void CheckParetoBudget(int points, long budget, const std::string& key);

}  // namespace dobtc
