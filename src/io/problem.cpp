#include "dobtc/problem.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "dobtc/errors.hpp"
#include "dobtc/metrics.hpp"
#include "dobtc/noise.hpp"
#include "problem_reader.hpp"

namespace dobtc {
namespace {

using internal::Join;
using internal::Section;
using internal::TypeName;
using internal::ValueReader;

/// Builds a Problem from a parsed document, section by section (SPEC 8). The readers of each
/// section are shared with vehicle problems (problem_reader.hpp).
class ProblemParser {
 public:
  ProblemParser(const std::string& source, const toml::table& root)
      : reader_(source), root_(reader_, "", root) {}

  Problem Parse() {
    root_.AllowOnly({"name", "model", "channel", "simulation", "sensors", "scenario", "gains",
                     "search", "objective"},
                    "name, [model], [channel], [simulation], [sensors], [[scenario]], [gains], "
                    "[search], [objective]");
    problem_.path = reader_.Source();
    ReadName();
    ReadModel();
    ReadChannel();
    ReadSimulation();
    ReadSensors();
    ReadScenarios();
    ReadGains();  // before [search], whose Gamma boxes follow the baseline's order
    ReadSearch();
    ReadObjective();
    return std::move(problem_);
  }

 private:
  /// The top-level table `name`, or nullptr if absent; throws if it is not a table.
  const toml::table* SectionTable(std::string_view name) const {
    return root_.SubTable(name, "[" + std::string(name) + "]");
  }

  void ReadName() { problem_.name = internal::ReadProblemName(root_); }

  void ReadModel() {
    const toml::table* t = SectionTable("model");
    if (!t) return;
    const Section s(reader_, "[model] ", *t);
    const auto fields = internal::QuadrotorFields(problem_.params);
    std::vector<std::string> allowed;
    for (const auto& [key, out] : fields) allowed.emplace_back(key);
    s.AllowOnly(allowed);
    for (const auto& [key, out] : fields)
      if (const auto x = s.Positive(key)) *out = *x;
  }

  void ReadChannel() {
    const toml::table* t = SectionTable("channel");
    if (t) {
      const Section s(reader_, "[channel] ", *t);
      s.AllowOnly({"name", "F", "Fplus", "reference"});
      if (const auto c = s.Choice<Channel>("name", ChannelFromString, ChannelNames()))
        problem_.channel = *c;
      if (const auto F = internal::ReadF(s)) problem_.F = *F;
      if (const auto Fp = s.Pair("Fplus")) problem_.Fplus = *Fp;
    }
    problem_.reference = Reference::Step(internal::PaperStep(problem_.channel));
    if (const toml::node* r = t ? t->get("reference") : nullptr)
      problem_.reference = internal::ReadReference(reader_, *r, "[channel] reference");
  }

  void ReadSimulation() {
    const toml::table* t = SectionTable("simulation");
    if (!t) return;
    internal::ReadSimulation(Section(reader_, "[simulation] ", *t), problem_.sim);
  }

  /// [sensors] (SPEC 11), after [simulation] (the delay's and cutoff's bounds need h, T).
  void ReadSensors() {
    const toml::table* t = SectionTable("sensors");
    if (!t) return;
    problem_.sensors =
        internal::ReadSensors(Section(reader_, "[sensors] ", *t), problem_.sim, &problem_.noise);
    sensors_line_ = internal::LineOf(*t);
  }

  void ReadScenarios() {
    std::vector<ScenarioSpec> specs;
    std::int64_t total = 0;
    internal::ReadScenarioList(
        root_, "an empty scenario list (add at least one [[scenario]] with a family)",
        internal::kMaxScenarioCount, "rollouts per evaluation", [&](const Section& section) {
          specs.push_back(internal::ReadScenario(section));
          total += specs.back().count;
          return specs.back().count;
        });
    if (problem_.sensors.Active() &&
        total * problem_.noise.count > internal::kMaxScenarioCount)
      reader_.Fail(sensors_line_, "[sensors] count",
                   std::to_string(total) + " scenarios x " + std::to_string(problem_.noise.count) +
                       " noise draws = " + std::to_string(total * problem_.noise.count) +
                       " rollouts per evaluation, more than the " +
                       std::to_string(internal::kMaxScenarioCount) + " allowed");
    // Expanded only once the total is known to be within bounds.
    problem_.scenarios.reserve(static_cast<std::size_t>(total));
    for (const ScenarioSpec& spec : specs) {
      problem_.scenario_specs.push_back(spec);
      for (const Disturbance& d : SampleScenarios(spec)) problem_.scenarios.push_back(d);
    }
  }

  void ReadGains() {
    const toml::table* t = SectionTable("gains");
    if (!t)
      reader_.Fail(0, "[gains]",
                   "missing [gains]: the baseline gains delta1, delta2, K, L, Gamma are required");
    problem_.baseline = internal::ReadGains(Section(reader_, "[gains] ", *t));
  }

  void ReadSearch() {
    const toml::table* t = SectionTable("search");
    if (!t) return;
    problem_.search = internal::ReadSearch(Section(reader_, "[search] ", *t),
                                           problem_.baseline.Gamma.size(), "[gains] Gamma");
  }

  void ReadObjective() {
    const toml::table* t = SectionTable("objective");
    if (!t) return;
    const Section s(reader_, "[objective] ", *t);
    s.AllowOnly(internal::ObjectiveKeys(),
                "a metric (" + Join(internal::WeightMetricNames()) +
                    ") or aggregate, normalize, u_max_limit, tv_limit");
    internal::ReadObjectiveKeys(s, *t, problem_.objective);
  }

  ValueReader reader_;
  Section root_;
  Problem problem_;
  int sensors_line_ = 0;
};

}  // namespace

LoopSetup Problem::Setup() const {
  return MakeLoopSetup(params, channel, F, Fplus, reference, sim, sensors);
}

std::vector<std::uint64_t> Problem::NoiseKeys() const {
  return NoiseDrawKeys(noise, Draws());
}

Problem ParseProblem(const std::string& toml_text, const std::string& source) {
  const toml::table root = internal::ParseToml(toml_text, source);
  return ProblemParser(source, root).Parse();
}

Problem LoadProblem(const std::string& path, std::string* text) {
  std::string content = internal::ReadProblemText(path);
  Problem p = ParseProblem(content, path);
  if (text) *text = std::move(content);
  return p;
}

}  // namespace dobtc
