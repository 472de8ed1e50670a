// dobtc check PROBLEM... [--gains GAINS.json] [--json OUT|-] [--markdown OUT.md] [--threads N]
// The stability criteria of SPEC 7 (C1-C6, D1, D2) for each problem's gains (SPEC 9).

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "dobtc/atomic_file.hpp"
#include "dobtc/check_report.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/problem_api.hpp"
#include "dobtc/rollout_farm.hpp"

namespace dobtc::cli {
namespace {

struct CheckArgs {
  std::vector<std::string> problems;
  std::string gains, json, markdown;
  int threads = 2;
  bool threads_given = false;
};

/// A word of a shell command line, quoted when it needs to be.
std::string ShellWord(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLM"
                                                       "NOPQRSTUVWXYZ0123456789_-./=+:,@%") ==
                                       std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

/// The problem arguments as written: "DIR/*.toml" when they are exactly the .toml files of
/// one directory (what the shell expanded), else the paths themselves.
std::string ProblemWords(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::string joined;
  for (const std::string& p : paths) joined += (joined.empty() ? "" : " ") + ShellWord(p);
  if (paths.size() < 2) return joined;
  const fs::path dir = fs::path(paths[0]).parent_path();
  std::set<std::string> given;
  for (const std::string& p : paths) {
    const fs::path fp(p);
    if (fp.parent_path() != dir || fp.extension() != ".toml") return joined;
    given.insert(fp.filename().string());
  }
  std::set<std::string> present;
  std::error_code ec;
  for (fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->path().extension() == ".toml" && name[0] != '.') present.insert(name);
  }
  if (ec || given != present || given.size() != paths.size()) return joined;
  return (dir.empty() ? std::string() : ShellWord(dir.string()) + "/") + "*.toml";
}

std::string CommandLine(const CheckArgs& a) {
  std::string s = "dobtc check " + ProblemWords(a.problems);
  if (!a.gains.empty()) s += " --gains " + ShellWord(a.gains);
  if (!a.json.empty()) s += " --json " + ShellWord(a.json);
  if (!a.markdown.empty()) s += " --markdown " + ShellWord(a.markdown);
  if (a.threads_given) s += " --threads " + std::to_string(a.threads);
  return s;
}

int RunCheck(const CheckArgs& a) {
  if (a.json == "-" && a.markdown == "-")
    throw InputError("--json/--markdown", 0, "", "only one of them can be - (stdout)");
  // All inputs first: exit 2 before any output. Vehicle problems (a [vehicle] table) are
  // checked on their own (per channel C1-C5, D1, D2; C6 on the vehicle).
  std::vector<std::unique_ptr<ProblemApi>> problems;
  std::size_t vehicles = 0;
  for (const std::string& path : a.problems) {
    problems.push_back(OpenProblem(path));
    CheckSameFileOnEveryRank(path, problems.back()->Text());  // an MPI run's ranks
    vehicles += problems.back()->Kind() == "vehicle" ? 1 : 0;
  }
  if (vehicles > 0 && vehicles != problems.size())
    throw InputError("check", 0, "", "give vehicle problems and channel problems to separate "
                                     "check commands (their gains files differ)");
  if (vehicles > 0 && !a.markdown.empty())
    throw InputError("--markdown", 0, "", "is for channel problems; use --json for vehicles");
  // One --gains file for every problem, read in their kind's form (a vehicle file's notes
  // once per problem: the channels it leaves out keep each problem's own gains).
  std::vector<nlohmann::json> gains(problems.size());
  if (!a.gains.empty()) {
    for (std::size_t i = 0; i < problems.size(); ++i)
      gains[i] = vehicles > 0 || i == 0 ? problems[i]->ReadGainsFile(a.gains) : gains[0];
  }
  if (!a.json.empty()) CheckOutputPath(a.json, "--json");  // before the work, not after
  if (!a.markdown.empty()) CheckOutputPath(a.markdown, "--markdown");
  std::vector<CheckOutcome> outcomes;
  bool all_hold = true;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    outcomes.push_back(problems[i]->CheckReport(gains[i], a.threads));
    all_hold = all_hold && outcomes.back().ok;
  }

  if (!a.json.empty()) {
    nlohmann::ordered_json j;
    if (outcomes.size() == 1) {
      j = outcomes[0].json;
    } else {
      j = nlohmann::ordered_json::array();
      for (const CheckOutcome& c : outcomes) j.push_back(c.json);
    }
    WriteOutput(a.json, j.dump(2) + "\n");
  }
  if (!a.markdown.empty()) {
    std::vector<CheckedProblem> rows;
    for (const CheckOutcome& c : outcomes) rows.push_back(*c.channel);
    WriteOutput(a.markdown, CheckMarkdown(CommandLine(a), rows));
  }
  if (a.json != "-" && a.markdown != "-") {
    std::size_t ok = 0;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      std::cout << (i ? "\n" : "") << outcomes[i].text;
      ok += outcomes[i].ok ? 1 : 0;
    }
    if (vehicles == 0 && outcomes.size() > 1)
      std::cout << "\n" << ok << " of " << outcomes.size() << " problems satisfy every criterion\n";
  }
  return all_hold ? 0 : 1;
}

}  // namespace

Command AddCheckCommand(CLI::App& app) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "Check each PROBLEM's [gains] (or --gains) against the stability criteria of SPEC 7:\n"
      "C1 observer polynomial Hurwitz (eq. 6 corrected), C2 Gamma_bar > 0, C3 K > (L^2+1)/2,\n"
      "C4 positivity, C5 F+ F = 1, C6 |roll|, |pitch| < pi/2 (simulated), D1 sampled reaching\n"
      "law, D2 sampled observer spectral radius < 1. Exit 0 if all hold, 1 if any fails.\n"
      "A vehicle problem (SPEC 10): C1-C5, D1, D2 per channel, C6 on the coupled vehicle's\n"
      "trajectories, the rotor saturation share, and what the altitude reference means.");
  sub->add_option("problem", a->problems, "problem file(s) (TOML, SPEC 8)")->required();
  sub->add_option("--gains", a->gains,
                  "gains JSON {delta1, delta2, K, L, Gamma} replacing every problem's [gains]")
      ->check(NonEmptyPath);
  sub->add_option("--json", a->json,
                  "write the report as JSON (an array for several problems), - for stdout")
      ->check(NonEmptyPath);
  sub->add_option("--markdown", a->markdown,
                  "write a markdown table (one row per problem) with a summary, - for stdout")
      ->check(NonEmptyPath);
  CLI::Option* threads =
      sub->add_option("--threads", a->threads,
                      "OpenMP threads for C6 (results do not depend on it)")
          ->check(CLI::Range(1, 256))
          ->capture_default_str();
  return {sub, [a, threads] {
            a->threads_given = threads->count() > 0;
            return RunCheck(*a);
          }};
}

}  // namespace dobtc::cli
