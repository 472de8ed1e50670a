// dobtc simulate PROBLEM [--gains GAINS.json] [--json OUT|-] [--trajectory OUT.csv] (SPEC 9)

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "dobtc/problem_api.hpp"
#include "dobtc/rollout_farm.hpp"

namespace dobtc::cli {
namespace {

struct SimulateArgs {
  std::string problem, gains, json, trajectory;
  int scenario = 0;
  int plant = 0;
  int noise = 0;
  long stride = 1;
  int threads = 2;
};

int RunSimulate(const SimulateArgs& a) {
  const std::unique_ptr<ProblemApi> problem = OpenProblem(a.problem);
  CheckSameFileOnEveryRank(a.problem, problem->Text());  // an MPI run's ranks (rollout_farm.hpp)
  const RunOutcome out = problem->SimulateToFiles(
      SimulateFiles{a.gains, a.json, a.trajectory, {a.scenario, a.plant, a.noise, a.stride}},
      a.threads);
  std::cout << out.text;
  return out.ok ? 0 : 1;
}

}  // namespace

Command AddSimulateCommand(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Simulate every scenario of PROBLEM with its [gains] (or --gains) and print the SPEC 6\n"
      "metrics (ISE, IAE, ITAE, est_rms, effort, u_max, tv_per_s, ss_err). Exit 1 if any\n"
      "rollout diverges. A vehicle problem (a [vehicle] table, SPEC 10) runs the four channels\n"
      "together and prints each channel's metrics and the vehicle's rotor_sat_frac and\n"
      "omega_peak; with [uncertainty], a summary over the plant draws. With sensors (SPEC 11)\n"
      "every scenario runs once per noise draw; the JSON says which (\"noise\": r).");
  sub->add_option("problem", a->problem, "problem file (TOML, SPEC 8)")->required();
  sub->add_option("--gains", a->gains, "gains JSON {delta1, delta2, K, L, Gamma} overriding [gains] (vehicle:\n"
                  "{\"roll\": {...}, \"pitch\": ..., \"yaw\": ..., \"altitude\": ...})")
      ->check(NonEmptyPath);
  sub->add_option("--json", a->json, "write the metrics as JSON to this file, or - for stdout")
      ->check(NonEmptyPath);
  sub->add_option("--trajectory", a->trajectory,
                  "write one scenario's trajectory as CSV (t,r,xa,xb,U,d,dhat,zeta; with sensors also\n"
                  "the measured ya,yb; vehicle: every state, the four commands, the rotor speeds,\n"
                  "each channel's r, d, dhat, zeta, and with sensors its ya, yb)")
      ->check(NonEmptyPath);
  sub->add_option("--scenario", a->scenario, "scenario index for --trajectory")
      ->capture_default_str();
  sub->add_option("--plant", a->plant,
                  "vehicle problems: plant draw index for --trajectory ([uncertainty])")
      ->capture_default_str();
  sub->add_option("--noise", a->noise,
                  "noise draw index for --trajectory ([sensors] / [vehicle.sensors] count, SPEC 11)")
      ->capture_default_str();
  sub->add_option("--stride", a->stride, "keep every n-th sample in --trajectory")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "OpenMP threads (results do not depend on it)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  return {sub, [a] { return RunSimulate(*a); }};
}

}  // namespace dobtc::cli
