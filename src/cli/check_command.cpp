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

#include "cli/commands.hpp"
#include "dobtc/atomic_file.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/stability.hpp"

namespace dobtc::cli {
namespace {

struct CheckArgs {
  std::vector<std::string> problems;
  std::string gains, json, markdown;
  int threads = 2;
  bool threads_given = false;
};

struct Checked {
  Problem problem;
  Gains gains;
  StabilityReport report;
};

std::string Num(double x, const char* fmt = "%.6g") {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

std::string Root(const std::complex<double>& r) {
  if (r.imag() == 0.0) return Num(r.real());
  return Num(r.real()) + (r.imag() < 0 ? " - " : " + ") + Num(std::fabs(r.imag())) + "j";
}

std::string GainsLine(const Gains& g) {
  std::string s = "delta1 = " + Num(g.delta1) + ", delta2 = " + Num(g.delta2) +
                  ", K = " + Num(g.K) + ", L = " + Num(g.L) + ", Gamma = [";
  for (std::size_t j = 0; j < g.Gamma.size(); ++j) s += (j ? ", " : "") + Num(g.Gamma[j]);
  return s + "]";
}

nlohmann::ordered_json ReportJson(const Checked& c) {
  nlohmann::ordered_json j;
  j["problem"] = c.problem.name;
  j["channel"] = std::string(ToString(c.problem.channel));
  j["gains"] = GainsToOrderedJson(c.gains);
  j["criteria"] = CriteriaToJson(c.report.criteria);
  j["observer_roots"] = nlohmann::ordered_json::array();
  for (const auto& r : c.report.observer_roots)
    j["observer_roots"].push_back(nlohmann::ordered_json::array({r.real(), r.imag()}));
  j["slowest_time_constant"] = JsonNumber(c.report.slowest_time_constant);
  j["all_hold"] = c.report.AllHold();
  return j;
}

std::string ReportTable(const Checked& c) {
  const Problem& p = c.problem;
  std::string out = p.name + ": " + std::string(ToString(p.channel)) + " channel, " +
                    std::string(ToString(p.sim.switch_function)) + ", " +
                    std::string(ToString(p.sim.quadrature)) + " quadrature, h = " +
                    Num(p.sim.h) + " s\n  gains: " + GainsLine(c.gains) + "\n";
  char buf[1024];
  std::snprintf(buf, sizeof buf, "  %-3s %-5s %13s %13s  %s\n", "id", "holds", "value", "margin",
                "note");
  out += buf;
  for (const Criterion& k : c.report.criteria) {
    std::snprintf(buf, sizeof buf, "  %-3s %-5s %13s %13s  %s\n", k.id.c_str(),
                  k.holds ? "yes" : "NO", Num(k.value, "%.6g").c_str(),
                  Num(k.margin, "%.6g").c_str(), k.note.c_str());
    out += buf;
  }
  out += "  observer roots (C1):";
  for (std::size_t i = 0; i < c.report.observer_roots.size(); ++i)
    out += (i ? ", " : " ") + Root(c.report.observer_roots[i]);
  out += "\n  slowest time constant: " + Num(c.report.slowest_time_constant) + " s\n";
  std::string failed;
  for (const Criterion& k : c.report.criteria)
    if (!k.holds) failed += (failed.empty() ? "" : ", ") + k.id;
  out += failed.empty() ? "  all criteria hold\n" : "  FAILS: " + failed + "\n";
  return out;
}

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

/// The unit of each criterion's margin, for the table's legend.
const char* MarginMeaning(const std::string& id) {
  if (id == "C1") return "-max Re(root) of p(s) [1/s]";
  if (id == "C2") return "Gamma_bar = Gamma_0 - sum_{j>=1} Gamma_j^2 - 1/2";
  if (id == "C3") return "K - (L^2 + 1)/2";
  if (id == "C4") return "the smallest of delta1, delta2, K, L, eta, Gamma_j";
  if (id == "C5") return "1e-9 - |F+ F - 1|";
  if (id == "C6") return "pi/2 - max |roll| or |pitch| [rad]";
  if (id == "D1") return "2 - (K + L/phi) h (sat, tanh) or 2 - K h (sgn)";
  if (id == "D2") return "1 - spectral radius of the sampled observer";
  return "";
}

std::string MarginCell(const Criterion& k) {
  std::string v = Num(k.margin, "%.4g");
  if (k.id == "C6" && std::isinf(k.margin)) v = "diverged";
  return k.holds ? v : "**" + v + " ✗**";
}

std::string Markdown(const CheckArgs& a, const std::vector<Checked>& rows) {
  std::vector<std::string> ids;  // the criteria in report order, as they appear
  for (const Checked& c : rows)
    for (const Criterion& k : c.report.criteria)
      if (std::find(ids.begin(), ids.end(), k.id) == ids.end()) ids.push_back(k.id);

  std::string md = "# Stability criteria (SPEC 7) of " + std::to_string(rows.size()) +
                   " problem(s)\n\nGenerated by: `" + CommandLine(a) +
                   "` (from the repository root)\n\n";
  md += "Each cell is the criterion's margin: > 0 means it holds, **bold ✗** marks a failure. "
        "Margins:";
  for (const std::string& id : ids)
    md += std::string(id == ids.front() ? " " : "; ") + id + " " + MarginMeaning(id);
  md += ".\n\n";

  // Summary: computed from the rows.
  std::size_t all_ok = 0;
  for (const Checked& c : rows) all_ok += c.report.AllHold() ? 1 : 0;
  md += "## Summary\n\n" + std::to_string(rows.size() - all_ok) + " of " +
        std::to_string(rows.size()) + " rows fail at least one criterion";
  md += all_ok ? " (" + std::to_string(all_ok) + " pass all).\n\n" : ".\n\n";
  std::string holds_everywhere;
  for (const std::string& id : ids) {
    std::vector<std::pair<double, std::string>> fails;  // (margin, problem)
    const Criterion* tightest = nullptr;
    std::string tightest_row;
    std::string note;
    for (const Checked& c : rows) {
      const Criterion* k = c.report.Find(id);
      if (!k) continue;
      if (note.empty()) note = k->note;
      if (!k->holds) fails.emplace_back(k->margin, c.problem.name);
      else if (!tightest || k->margin < tightest->margin) {
        tightest = k;
        tightest_row = c.problem.name;
      }
    }
    if (fails.empty()) {
      holds_everywhere += (holds_everywhere.empty() ? "" : ", ") + id +
                          (tightest ? " (smallest margin " + Num(tightest->margin, "%.4g") +
                                          ", " + tightest_row + ")"
                                    : std::string());
      continue;
    }
    std::sort(fails.begin(), fails.end());
    md += "- **" + id + "** (" + MarginMeaning(id) + ") fails in " +
          std::to_string(fails.size()) + " of " + std::to_string(rows.size()) + " rows";
    constexpr std::size_t kListAll = 8;  // longer lists give the range instead
    if (fails.size() <= kListAll) {
      md += ": ";
      for (std::size_t i = 0; i < fails.size(); ++i)
        md += (i ? ", " : "") + fails[i].second + " (" + Num(fails[i].first, "%.4g") + ")";
    } else {
      md += ", margins from " + Num(fails.front().first, "%.4g") + " (" + fails.front().second +
            ") to " + Num(fails.back().first, "%.4g") + " (" + fails.back().second + ")";
    }
    md += ".\n";
  }
  if (!holds_everywhere.empty()) md += "- Hold in every row: " + holds_everywhere + ".\n";
  md += "\n";

  // The table.
  md += "| problem | gains (delta1, delta2, K, L; Gamma) |";
  for (const std::string& id : ids) md += " " + id + " |";
  md += " all |\n|---|---|";
  for (std::size_t i = 0; i < ids.size(); ++i) md += "---:|";
  md += ":---:|\n";
  for (const Checked& c : rows) {
    const Gains& g = c.gains;
    std::string gains = Num(g.delta1) + ", " + Num(g.delta2) + ", " + Num(g.K) + ", " +
                        Num(g.L) + "; [";
    for (std::size_t j = 0; j < g.Gamma.size(); ++j) gains += (j ? ", " : "") + Num(g.Gamma[j]);
    md += "| " + c.problem.name + " | " + gains + "] |";
    for (const std::string& id : ids) {
      const Criterion* k = c.report.Find(id);
      md += " " + (k ? MarginCell(*k) : std::string("-")) + " |";
    }
    md += c.report.AllHold() ? " yes |\n" : " **no** |\n";
  }

  // The distinct notes: what each criterion checked (and the paper's misprints).
  md += "\n## Notes\n\n";
  for (const std::string& id : ids) {
    std::vector<std::string> notes;
    for (const Checked& c : rows) {
      const Criterion* k = c.report.Find(id);
      if (k && std::find(notes.begin(), notes.end(), k->note) == notes.end())
        notes.push_back(k->note);
    }
    // Notes that carry per-row numbers (C3, C4, C6) differ in every row: show two of them.
    constexpr std::size_t kMaxNotes = 2;
    for (std::size_t i = 0; i < notes.size() && i < kMaxNotes; ++i)
      md += "- " + id + ": " + notes[i] + "\n";
    if (notes.size() > kMaxNotes)
      md += "- " + id + ": (" + std::to_string(notes.size() - kMaxNotes) +
            " more variants with each row's numbers: `dobtc check PROBLEM`)\n";
  }
  return md;
}

int RunCheck(const CheckArgs& a) {
  if (a.json == "-" && a.markdown == "-")
    throw InputError("--json/--markdown", 0, "", "only one of them can be - (stdout)");
  const bool gains_given = !a.gains.empty();
  const Gains override_gains = gains_given ? LoadGainsFile(a.gains) : Gains{};
  std::vector<Checked> rows;
  for (const std::string& path : a.problems) {  // all inputs first: exit 2 before any output
    Checked c{LoadProblem(path), Gains{}, {}};
    c.gains = gains_given ? override_gains : c.problem.baseline;
    rows.push_back(std::move(c));
  }
  if (!a.json.empty()) CheckOutputPath(a.json, "--json");  // before the work, not after
  if (!a.markdown.empty()) CheckOutputPath(a.markdown, "--markdown");
  bool all_hold = true;
  for (Checked& c : rows) {
    c.report = CheckStability(c.problem, c.gains, a.threads);
    all_hold = all_hold && c.report.AllHold();
  }

  if (!a.json.empty()) {
    nlohmann::ordered_json j;
    if (rows.size() == 1) {
      j = ReportJson(rows[0]);
    } else {
      j = nlohmann::ordered_json::array();
      for (const Checked& c : rows) j.push_back(ReportJson(c));
    }
    WriteOutput(a.json, j.dump(2) + "\n");
  }
  if (!a.markdown.empty()) WriteOutput(a.markdown, Markdown(a, rows));
  if (a.json != "-" && a.markdown != "-") {
    std::size_t ok = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      std::cout << (i ? "\n" : "") << ReportTable(rows[i]);
      ok += rows[i].report.AllHold() ? 1 : 0;
    }
    if (rows.size() > 1)
      std::cout << "\n" << ok << " of " << rows.size() << " problems satisfy every criterion\n";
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
      "law, D2 sampled observer spectral radius < 1. Exit 0 if all hold, 1 if any fails.");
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
