#include "dobtc/problem.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "dobtc/errors.hpp"
#include "dobtc/input_file.hpp"
#include "dobtc/metrics.hpp"

namespace dobtc {
namespace {

/// `count` above this, in one [[scenario]] block or summed over all of them, is taken for a
/// typo: a million rollouts of the default loop is already hours of work per evaluation, and
/// the scenarios are expanded (held in memory) at parse time, so the total is checked before.
constexpr std::int64_t kMaxScenarioCount = 1'000'000;
/// The simpson-window ring's bound (quadrature.hpp says what sets it).
constexpr std::int64_t kMaxWindow = kMaxWindowIntervals;
/// A problem file is a few kilobytes; more than this is not one (and /dev/zero never ends).
constexpr std::uintmax_t kMaxProblemFileBytes = 4u << 20;
/// The bound on N = T/h (simulation.hpp says what sets it).
constexpr double kMaxSteps = kMaxRolloutSteps;

// The spellings of problem.hpp's enums, in one place (ToString below and the parser).
constexpr std::pair<ConstraintSet, std::string_view> kConstraintSets[] = {
    {ConstraintSet::kPaper, "paper"},
    {ConstraintSet::kHurwitz, "hurwitz"},
    {ConstraintSet::kNone, "none"}};
constexpr std::pair<Aggregate, std::string_view> kAggregates[] = {{Aggregate::kMean, "mean"},
                                                                  {Aggregate::kMax, "max"}};
constexpr std::pair<Normalize, std::string_view> kNormalizes[] = {
    {Normalize::kNone, "none"}, {Normalize::kBaseline, "baseline"}};

template <typename E, std::size_t N>
std::string_view NameIn(const std::pair<E, std::string_view> (&table)[N], E e) {
  for (const auto& [v, s] : table)
    if (v == e) return s;
  return "?";
}
template <typename E, std::size_t N>
std::optional<E> ParseIn(const std::pair<E, std::string_view> (&table)[N], std::string_view s) {
  for (const auto& [v, n] : table)
    if (n == s) return v;
  return std::nullopt;
}
template <typename E, std::size_t N>
std::string NamesIn(const std::pair<E, std::string_view> (&table)[N]) {
  std::string out;
  for (const auto& [v, n] : table) out += (out.empty() ? "" : " | ") + std::string(n);
  return out;
}

std::optional<ConstraintSet> ConstraintSetFromString(std::string_view s) {
  return ParseIn(kConstraintSets, s);
}
std::optional<Aggregate> AggregateFromString(std::string_view s) { return ParseIn(kAggregates, s); }
std::optional<Normalize> NormalizeFromString(std::string_view s) { return ParseIn(kNormalizes, s); }

/// The paper's step reference of each channel (section IV: 0.4, 0.5, 0.3 rad and 25 m).
double PaperStep(Channel c) {
  switch (c) {
    case Channel::kRoll: return 0.4;
    case Channel::kPitch: return 0.5;
    case Channel::kYaw: return 0.3;
    case Channel::kAltitude: return 25.0;
  }
  return 0.0;
}

/// A number as messages show it: enough digits to tell 1e-4 from 1.0001e-4.
std::string Show(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string TypeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time: return "a date/time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

int LineOf(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

/// Reads single TOML values of one source; every failure is an InputError naming the source,
/// the node's line and the key.
class ValueReader {
 public:
  explicit ValueReader(std::string source) : source_(std::move(source)) {}

  const std::string& Source() const { return source_; }

  [[noreturn]] void Fail(int line, const std::string& key, const std::string& what) const {
    throw InputError(source_, line, key, what);
  }
  [[noreturn]] void Fail(const toml::node& at, const std::string& key,
                         const std::string& what) const {
    Fail(LineOf(at), key, what);
  }

  /// A finite number; TOML integers are accepted (h = 1 means 1.0).
  double Number(const toml::node& n, const std::string& key) const {
    double x = 0.0;
    if (const auto* i = n.as_integer())
      x = static_cast<double>(i->get());
    else if (const auto* f = n.as_floating_point())
      x = f->get();
    else
      Fail(n, key, "must be a number (got " + TypeName(n) + ")");
    if (!std::isfinite(x)) Fail(n, key, "must be finite (got " + Show(x) + ")");
    return x;
  }

  std::int64_t Integer(const toml::node& n, const std::string& key) const {
    const auto* i = n.as_integer();
    if (!i) Fail(n, key, "must be an integer (got " + TypeName(n) + ")");
    return i->get();
  }

  const std::string& String(const toml::node& n, const std::string& key) const {
    const auto* s = n.as_string();
    if (!s) Fail(n, key, "must be a string (got " + TypeName(n) + ")");
    return s->get();
  }

  const toml::array& Array(const toml::node& n, const std::string& key,
                           const std::string& expected) const {
    const auto* a = n.as_array();
    if (!a) Fail(n, key, "must be " + expected + " (got " + TypeName(n) + ")");
    return *a;
  }

  /// Exactly two numbers [a, b].
  std::array<double, 2> Pair(const toml::node& n, const std::string& key) const {
    const toml::array& a = Array(n, key, "an array of 2 numbers");
    if (a.size() != 2)
      Fail(n, key,
           "must be an array of 2 numbers (got " + std::to_string(a.size()) + " entries)");
    return {Number(a[0], key), Number(a[1], key)};
  }

  /// A search box [lo, hi], lo <= hi.
  Box BoxOf(const toml::node& n, const std::string& key) const {
    const toml::array& a = Array(n, key, "a [lo, hi] box");
    if (a.size() != 2)
      Fail(n, key, "must be a [lo, hi] box (got " + std::to_string(a.size()) + " entries)");
    const double lo = Number(a[0], key), hi = Number(a[1], key);
    if (lo > hi) Fail(n, key, "lo > hi in [" + Show(lo) + ", " + Show(hi) + "]");
    // The unit-cube map needs hi - lo (linear) or hi / lo (log boxes, lo > 0) as a number.
    if (!std::isfinite(hi - lo))
      Fail(n, key, "the span hi - lo of [" + Show(lo) + ", " + Show(hi) + "] overflows");
    if (lo > 0.0 && !std::isfinite(hi / lo))
      Fail(n, key, "the ratio hi / lo of [" + Show(lo) + ", " + Show(hi) + "] overflows");
    return {lo, hi};
  }

  /// A scenario parameter: a number x (the range [x, x]) or a range [lo, hi], lo <= hi.
  Range RangeOf(const toml::node& n, const std::string& key) const {
    if (n.is_array()) {
      const toml::array& a = *n.as_array();
      if (a.size() != 2)
        Fail(n, key, "a range must be [lo, hi] (got " + std::to_string(a.size()) + " entries)");
      const double lo = Number(a[0], key), hi = Number(a[1], key);
      if (lo > hi) Fail(n, key, "lo > hi in [" + Show(lo) + ", " + Show(hi) + "]");
      return {lo, hi};
    }
    if (!n.is_number())
      Fail(n, key, "must be a number or a [lo, hi] range (got " + TypeName(n) + ")");
    const double x = Number(n, key);
    return {x, x};
  }

 private:
  std::string source_;
};

/// One table of the file. `prefix` is how its keys are named in messages: "[simulation] ",
/// "[[scenario]] #2 ", "[channel] reference.", or "" for the top level.
class Section {
 public:
  Section(const ValueReader& reader, std::string prefix, const toml::table& table)
      : reader_(reader), prefix_(std::move(prefix)), table_(table) {}

  std::string Key(std::string_view key) const { return prefix_ + std::string(key); }
  const toml::table& Table() const { return table_; }
  const toml::node* Find(std::string_view key) const { return table_.get(key); }
  /// The line of `key`, or of the table when the key is absent.
  int LineOf(std::string_view key) const {
    const toml::node* n = Find(key);
    return n ? dobtc::LineOf(*n) : dobtc::LineOf(table_);
  }

  [[noreturn]] void Fail(std::string_view key, const std::string& what) const {
    reader_.Fail(LineOf(key), Key(key), what);
  }

  /// Rejects the first key not in `allowed` (naming `expected` or the allowed list).
  void AllowOnly(const std::vector<std::string>& allowed, const std::string& expected = "") const {
    for (const auto& [k, v] : table_) {
      bool ok = false;
      for (const auto& a : allowed) ok = ok || k.str() == a;
      if (ok) continue;
      const int line = k.source().begin.line > 0 ? static_cast<int>(k.source().begin.line)
                                                 : dobtc::LineOf(v);
      // At the top level a table is shown as it is written: [name] or [[name]].
      std::string shown(k.str());
      if (prefix_.empty() && v.is_table()) shown = "[" + shown + "]";
      if (prefix_.empty() && v.is_array_of_tables()) shown = "[[" + shown + "]]";
      reader_.Fail(line, Key(shown),
                   "unknown key (expected " + (expected.empty() ? Join(allowed) : expected) + ")");
    }
  }

  std::optional<double> Number(std::string_view key) const {
    const toml::node* n = Find(key);
    if (!n) return std::nullopt;
    return reader_.Number(*n, Key(key));
  }
  double RequiredNumber(std::string_view key) const {
    if (!Find(key)) Fail(key, "missing (required)");
    return *Number(key);
  }
  /// A number that must be > 0.
  std::optional<double> Positive(std::string_view key) const {
    const auto x = Number(key);
    if (x && !(*x > 0.0)) Fail(key, "must be > 0 (got " + Show(*x) + ")");
    return x;
  }
  std::optional<std::int64_t> Integer(std::string_view key) const {
    const toml::node* n = Find(key);
    if (!n) return std::nullopt;
    return reader_.Integer(*n, Key(key));
  }
  std::optional<std::string> String(std::string_view key) const {
    const toml::node* n = Find(key);
    if (!n) return std::nullopt;
    return reader_.String(*n, Key(key));
  }
  /// One of a fixed set of spellings (`names` = "a | b | c" for the message).
  template <typename E>
  std::optional<E> Choice(std::string_view key, std::optional<E> (*from_string)(std::string_view),
                          const std::string& names) const {
    const auto s = String(key);
    if (!s) return std::nullopt;
    const std::optional<E> e = from_string(*s);
    if (!e) Fail(key, "unknown value \"" + *s + "\" (expected " + names + ")");
    return e;
  }
  std::optional<std::array<double, 2>> Pair(std::string_view key) const {
    const toml::node* n = Find(key);
    if (!n) return std::nullopt;
    return reader_.Pair(*n, Key(key));
  }
  std::optional<Box> BoxOf(std::string_view key) const {
    const toml::node* n = Find(key);
    if (!n) return std::nullopt;
    return reader_.BoxOf(*n, Key(key));
  }

 private:
  const ValueReader& reader_;
  std::string prefix_;
  const toml::table& table_;
};

/// Builds a Problem from a parsed document, section by section (SPEC 8).
class ProblemParser {
 public:
  ProblemParser(const std::string& source, const toml::table& root)
      : reader_(source), root_(reader_, "", root) {}

  Problem Parse() {
    root_.AllowOnly({"name", "model", "channel", "simulation", "scenario", "gains", "search",
                     "objective"},
                    "name, [model], [channel], [simulation], [[scenario]], [gains], [search], "
                    "[objective]");
    problem_.path = reader_.Source();
    ReadName();
    ReadModel();
    ReadChannel();
    ReadSimulation();
    ReadScenarios();
    ReadGains();  // before [search], whose Gamma boxes follow the baseline's order
    ReadSearch();
    ReadObjective();
    return std::move(problem_);
  }

 private:
  /// The top-level table `name`, or nullptr if absent; throws if it is not a table.
  const toml::table* SectionTable(std::string_view name) const {
    const toml::node* n = root_.Find(name);
    if (!n) return nullptr;
    if (!n->is_table())
      reader_.Fail(*n, "[" + std::string(name) + "]",
                   "must be a table (got " + TypeName(*n) + ")");
    return n->as_table();
  }

  void ReadName() {
    if (const auto name = root_.String("name")) {
      if (name->empty()) root_.Fail("name", "must not be empty");
      problem_.name = *name;
    } else {
      problem_.name = std::filesystem::path(reader_.Source()).stem().string();
    }
  }

  void ReadModel() {
    const toml::table* t = SectionTable("model");
    if (!t) return;
    const Section s(reader_, "[model] ", *t);
    QuadrotorParameters& p = problem_.params;
    const std::pair<const char*, double*> fields[] = {
        {"m", &p.m},     {"g", &p.g},     {"l", &p.l},
        {"Ixx", &p.Ixx}, {"Iyy", &p.Iyy}, {"Izz", &p.Izz},
        {"Jr", &p.Jr},   {"k_thrust", &p.k_thrust}, {"b_drag", &p.b_drag}};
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
      if (const auto F = s.Pair("F")) {
        // F+ = F^T/(F^T F) (SPEC 1) needs F != 0.
        if ((*F)[0] == 0.0 && (*F)[1] == 0.0) s.Fail("F", "must not be [0, 0]");
        const double ftf = (*F)[0] * (*F)[0] + (*F)[1] * (*F)[1];
        if (!(ftf > 0.0) || !std::isfinite(ftf) || !std::isfinite((*F)[0] / ftf) ||
            !std::isfinite((*F)[1] / ftf))
          s.Fail("F", "F^T F = " + Show(ftf) + " under- or overflows: F+ = F^T/(F^T F) is not a "
                      "finite number (got [" + Show((*F)[0]) + ", " + Show((*F)[1]) + "])");
        problem_.F = *F;
      }
      if (const auto Fp = s.Pair("Fplus")) problem_.Fplus = *Fp;
    }
    problem_.reference = Reference::Step(PaperStep(problem_.channel));
    if (const toml::node* r = t ? t->get("reference") : nullptr)
      problem_.reference = ReadReference(*r);
  }

  /// `reference`: a number (a step), { kind = "step", value } or
  /// { kind = "sine", offset = 0, amplitude, frequency } (SPEC 4).
  Reference ReadReference(const toml::node& n) const {
    const std::string key = "[channel] reference";
    if (n.is_number()) return Reference::Step(reader_.Number(n, key));
    if (!n.is_table())
      reader_.Fail(n, key,
                   "must be a number (a step) or a table { kind = \"sine\", offset, amplitude, "
                   "frequency } (got " + TypeName(n) + ")");
    const Section s(reader_, key + ".", *n.as_table());
    const auto kind = s.String("kind");
    if (!kind) s.Fail("kind", "missing (\"step\" | \"sine\")");
    if (*kind == "step") {
      s.AllowOnly({"kind", "value"});
      return Reference::Step(s.RequiredNumber("value"));
    }
    if (*kind == "sine") {
      s.AllowOnly({"kind", "offset", "amplitude", "frequency"});
      const double offset = s.Number("offset").value_or(0.0);
      const double amplitude = s.RequiredNumber("amplitude");
      if (!s.Find("frequency")) s.Fail("frequency", "missing (required) [Hz]");
      return Reference::Sine(offset, amplitude, *s.Positive("frequency"));
    }
    s.Fail("kind", "unknown value \"" + *kind + "\" (expected step | sine)");
  }

  void ReadSimulation() {
    const toml::table* t = SectionTable("simulation");
    if (!t) return;
    const Section s(reader_, "[simulation] ", *t);
    s.AllowOnly({"h", "T", "quadrature", "window", "switch", "phi"});
    SimulationOptions& o = problem_.sim;
    if (const auto h = s.Positive("h")) o.h = *h;
    if (const auto T = s.Number("T")) o.T = *T;
    if (!(o.T >= o.h)) s.Fail("T", "must be >= h = " + Show(o.h) + " (got " + Show(o.T) + ")");
    if (o.T / o.h > kMaxSteps)
      s.Fail("T", "N = T/h = " + Show(o.T / o.h) + " samples, more than the " + Show(kMaxSteps) +
                      " allowed");
    if (const auto q = s.Choice<Quadrature>("quadrature", QuadratureFromString, QuadratureNames()))
      o.quadrature = *q;
    if (const auto w = s.Integer("window")) {
      // Simpson's rule pairs the intervals (SPEC 3).
      if (*w < 2) s.Fail("window", "must be >= 2 (got " + std::to_string(*w) + ")");
      if (*w % 2 != 0) s.Fail("window", "must be even (got " + std::to_string(*w) + ", odd)");
      if (*w > kMaxWindow)
        s.Fail("window", "must be <= " + std::to_string(kMaxWindow) + " intervals (got " +
                             std::to_string(*w) + ")");
      o.window = static_cast<int>(*w);
    }
    // A window longer than the horizon never fills: the rule would be plain simpson.
    if (o.quadrature == Quadrature::kSimpsonWindow && o.window > o.Steps() - 1)
      s.Fail("window", "the window of " + std::to_string(o.window) +
                           " intervals is longer than the horizon (N - 1 = " +
                           std::to_string(o.Steps() - 1) + " intervals of T = " + Show(o.T) +
                           ", h = " + Show(o.h) + ")");
    if (const auto sw =
            s.Choice<SwitchFunction>("switch", SwitchFunctionFromString, SwitchFunctionNames()))
      o.switch_function = *sw;
    if (const auto phi = s.Positive("phi")) o.phi = *phi;
  }

  void ReadScenarios() {
    const toml::node* n = root_.Find("scenario");
    const std::string what = "an empty scenario list (add at least one [[scenario]] with a family)";
    if (!n) reader_.Fail(0, "[[scenario]]", what);
    if (n->is_table())
      reader_.Fail(*n, "[[scenario]]", "must be an array of tables: write [[scenario]], not [scenario]");
    const toml::array& list = reader_.Array(*n, "[[scenario]]", "an array of tables");
    if (list.empty()) reader_.Fail(*n, "[[scenario]]", what);
    std::vector<ScenarioSpec> specs;
    std::int64_t total = 0;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string prefix = "[[scenario]] #" + std::to_string(i + 1) + " ";
      if (!list[i].is_table())
        reader_.Fail(list[i], prefix.substr(0, prefix.size() - 1),
                     "must be a table (got " + TypeName(list[i]) + ")");
      const Section section(reader_, prefix, *list[i].as_table());
      const ScenarioSpec spec = ReadScenario(section);
      total += spec.count;
      if (total > kMaxScenarioCount)
        section.Fail("count", "the scenarios add up to " + std::to_string(total) +
                                  " rollouts per evaluation, more than the " +
                                  std::to_string(kMaxScenarioCount) + " allowed");
      specs.push_back(spec);
    }
    // Expanded only once the total is known to be within bounds.
    problem_.scenarios.reserve(static_cast<std::size_t>(total));
    for (const ScenarioSpec& spec : specs) {
      problem_.scenario_specs.push_back(spec);
      for (const Disturbance& d : SampleScenarios(spec)) problem_.scenarios.push_back(d);
    }
  }

  ScenarioSpec ReadScenario(const Section& s) const {
    const auto family = s.Choice<Family>("family", FamilyFromString, FamilyNames());
    if (!family) s.Fail("family", "missing (" + FamilyNames() + ")");
    ScenarioSpec spec;
    spec.family = *family;
    spec.line = dobtc::LineOf(s.Table());

    const std::vector<std::string> names = FamilyParameterNames(spec.family);
    // A key of another family is most likely a wrong family, so say which family it is from.
    for (const auto& [k, v] : s.Table()) {
      const std::string key(k.str());
      if (key == "family" || key == "count" || key == "seed") continue;
      bool mine = false;
      for (const auto& p : names) mine = mine || key == p;
      if (mine) continue;
      std::vector<std::string> owners;
      for (Family f : {Family::kConstant, Family::kRamp, Family::kParabolic, Family::kChirp})
        for (const auto& p : FamilyParameterNames(f))
          if (p == key) owners.emplace_back(ToString(f));
      const std::string takes = std::string(ToString(spec.family)) + " takes " + Join(names);
      if (!owners.empty())
        s.Fail(key, "is a parameter of " + Join(owners) + ", not of family \"" +
                        std::string(ToString(spec.family)) + "\" (" + takes + ")");
      s.Fail(key, "unknown key (expected family, count, seed; " + takes + ")");
    }

    // Unset parameters are the family's paper preset (SPEC 2).
    const Disturbance preset = Disturbance::PaperPreset(spec.family);
    const std::pair<const char*, std::pair<Range*, double>> params[] = {
        {"d0", {&spec.d0, preset.d0}}, {"d1", {&spec.d1, preset.d1}},
        {"d2", {&spec.d2, preset.d2}}, {"v", {&spec.v, preset.v}},
        {"A", {&spec.A, preset.A}},    {"f0", {&spec.f0, preset.f0}},
        {"f1", {&spec.f1, preset.f1}}, {"Tc", {&spec.Tc, preset.Tc}}};
    for (const auto& [key, slot] : params) {
      const auto [range, preset_value] = slot;
      *range = {preset_value, preset_value};
      if (const toml::node* n = s.Find(key)) *range = reader_.RangeOf(*n, s.Key(key));
    }
    if (spec.family == Family::kChirp && !(spec.Tc.lo > 0.0))
      s.Fail("Tc", "must be > 0 (the chirp rate is (f1 - f0)/Tc), got " + Show(spec.Tc.lo));

    if (const auto count = s.Integer("count")) {
      if (*count < 1 || *count > kMaxScenarioCount)
        s.Fail("count", "must be in 1.." + std::to_string(kMaxScenarioCount) + " (got " +
                            std::to_string(*count) + ")");
      spec.count = static_cast<int>(*count);
    }
    if (const auto seed = s.Integer("seed")) {
      if (*seed < 0) s.Fail("seed", "must be >= 0 (got " + std::to_string(*seed) + ")");
      spec.seed = static_cast<std::uint64_t>(*seed);
    }
    return spec;
  }

  void ReadGains() {
    const toml::table* t = SectionTable("gains");
    if (!t)
      reader_.Fail(0, "[gains]",
                   "missing [gains]: the baseline gains delta1, delta2, K, L, Gamma are required");
    const Section s(reader_, "[gains] ", *t);
    s.AllowOnly({"delta1", "delta2", "K", "L", "Gamma"});
    Gains& g = problem_.baseline;
    g.delta1 = s.RequiredNumber("delta1");
    g.delta2 = s.RequiredNumber("delta2");
    g.K = s.RequiredNumber("K");
    g.L = s.RequiredNumber("L");
    const toml::node* n = s.Find("Gamma");
    if (!n) s.Fail("Gamma", "missing (required)");
    const std::string key = s.Key("Gamma");
    const std::string expected = "an array of 1.." + std::to_string(kMaxObserverOrder + 1) +
                                 " numbers (Gamma_0..Gamma_q, observer order q <= " +
                                 std::to_string(kMaxObserverOrder) + ")";
    const toml::array& a = reader_.Array(*n, key, expected);
    if (a.empty() || a.size() > static_cast<std::size_t>(kMaxObserverOrder + 1))
      reader_.Fail(*n, key, "must be " + expected + ", got " + std::to_string(a.size()));
    g.Gamma.clear();
    for (const toml::node& x : a) g.Gamma.push_back(reader_.Number(x, key));
  }

  void ReadSearch() {
    const toml::table* t = SectionTable("search");
    if (!t) return;
    const Section s(reader_, "[search] ", *t);
    s.AllowOnly({"delta1", "delta2", "K", "L", "Gamma", "constraints"});
    SearchSpace& box = problem_.search;
    box.delta1 = s.BoxOf("delta1");
    box.delta2 = s.BoxOf("delta2");
    box.K = s.BoxOf("K");
    box.L = s.BoxOf("L");
    if (const toml::node* n = s.Find("Gamma")) {
      const std::string key = s.Key("Gamma");
      const std::size_t q1 = problem_.baseline.Gamma.size();
      const std::string expected = "an array of q + 1 = " + std::to_string(q1) +
                                   " [lo, hi] boxes (the length of [gains] Gamma)";
      const toml::array& a = reader_.Array(*n, key, expected);
      if (a.size() != q1)
        reader_.Fail(*n, key, "must be " + expected + ", got " + std::to_string(a.size()));
      box.Gamma.clear();
      for (std::size_t j = 0; j < a.size(); ++j)
        box.Gamma.emplace_back(reader_.BoxOf(a[j], key + "[" + std::to_string(j) + "]"));
    }
    if (const auto c = s.Choice<ConstraintSet>("constraints", ConstraintSetFromString,
                                               NamesIn(kConstraintSets)))
      box.constraints = *c;
  }

  void ReadObjective() {
    const toml::table* t = SectionTable("objective");
    if (!t) return;
    const Section s(reader_, "[objective] ", *t);
    const std::vector<std::string>& metrics = Metrics::Names();
    std::vector<std::string> allowed = metrics;
    for (const char* k : {"aggregate", "normalize", "u_max_limit", "tv_limit"})
      allowed.emplace_back(k);
    s.AllowOnly(allowed, "a metric (" + Join(metrics) +
                             ") or aggregate, normalize, u_max_limit, tv_limit");
    Objective& o = problem_.objective;
    // Weights in SPEC 6 order. A zero weight is left out rather than kept: a diverged rollout's
    // metrics are +inf, and 0 * inf would turn its cost into NaN instead of +inf.
    bool any_weight = false;
    std::vector<std::pair<std::string, double>> weights;
    for (const auto& m : metrics) {
      const auto w = s.Number(m);
      if (!w) continue;
      any_weight = true;
      if (*w < 0.0) s.Fail(m, "weight must be >= 0 (got " + Show(*w) + ")");
      if (*w > 0.0) weights.emplace_back(m, *w);
    }
    if (any_weight) {
      if (weights.empty())
        reader_.Fail(*t, "[objective]", "at least one metric weight must be > 0");
      o.weights = std::move(weights);
    }
    if (const auto a = s.Choice<Aggregate>("aggregate", AggregateFromString, NamesIn(kAggregates)))
      o.aggregate = *a;
    if (const auto n = s.Choice<Normalize>("normalize", NormalizeFromString, NamesIn(kNormalizes)))
      o.normalize = *n;
    o.u_max_limit = ReadLimit(s, "u_max_limit");
    o.tv_limit = ReadLimit(s, "tv_limit");
  }

  /// A hard limit: a number > 0, or "baseline" (the baseline's value in each scenario).
  Limit ReadLimit(const Section& s, std::string_view key) const {
    const toml::node* n = s.Find(key);
    if (!n) return {};
    const std::string expected = "a number > 0 or \"baseline\"";
    if (const auto* str = n->as_string()) {
      if (str->get() != "baseline")
        s.Fail(key, "must be " + expected + " (got \"" + str->get() + "\")");
      return {Limit::Kind::kBaseline, 0.0};
    }
    if (!n->is_number()) s.Fail(key, "must be " + expected + " (got " + TypeName(*n) + ")");
    const double x = reader_.Number(*n, s.Key(key));
    if (!(x > 0.0)) s.Fail(key, "must be " + expected + " (got " + Show(x) + ")");
    return {Limit::Kind::kValue, x};
  }

  ValueReader reader_;
  Section root_;
  Problem problem_;
};

}  // namespace

LoopSetup Problem::Setup() const {
  LoopSetup setup;
  setup.model = MakeChannelModel(params, channel, F);
  if (Fplus) {  // a stated F+ replaces the pseudo-inverse (check C5 reports it)
    setup.model.Fp1 = (*Fplus)[0];
    setup.model.Fp2 = (*Fplus)[1];
  }
  setup.reference = reference;
  setup.sim = sim;
  return setup;
}

namespace {

/// TOML allows non-ASCII text only inside strings and comments (bare keys are ASCII). Anything
/// else is invalid TOML anyway, and toml++ 3.3.0 must not see it: its whitespace test
/// (is_non_ascii_horizontal_whitespace) reaches __builtin_unreachable() for e.g. U+00A1 there,
/// undefined behaviour in the release library (found by the problem fuzzer). So such a byte is
/// an InputError naming its line, before toml++ parses anything. A UTF-8 BOM at the start is
/// fine.
void RejectNonAsciiOutsideStrings(const std::string& t, const std::string& source) {
  enum class In { kCode, kComment, kBasic, kLiteral, kMlBasic, kMlLiteral } in = In::kCode;
  int line = 1;
  std::size_t i = t.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  for (; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      // Comments end here; so do basic and literal strings at the latest (a newline in them is
      // a TOML error that toml++ reports).
      if (in == In::kComment || in == In::kBasic || in == In::kLiteral) in = In::kCode;
      continue;
    }
    switch (in) {
      case In::kCode:
        if (static_cast<unsigned char>(c) >= 0x80)
          throw InputError(source, line, "",
                           "invalid TOML: a non-ASCII character outside a string or comment");
        if (c == '#') in = In::kComment;
        if (c == '"') {
          if (t.compare(i, 3, "\"\"\"") == 0) {
            in = In::kMlBasic;
            i += 2;
          } else {
            in = In::kBasic;
          }
        }
        if (c == '\'') {
          if (t.compare(i, 3, "\'\'\'") == 0) {
            in = In::kMlLiteral;
            i += 2;
          } else {
            in = In::kLiteral;
          }
        }
        break;
      case In::kComment: break;
      case In::kBasic:
        if (c == '\\') ++i;  // an escape: the next character is not the end
        else if (c == '"') in = In::kCode;
        break;
      case In::kLiteral:
        if (c == '\'') in = In::kCode;
        break;
      case In::kMlBasic:
        if (c == '\\') {
          ++i;
          if (i < t.size() && t[i] == '\n') ++line;
        } else if (t.compare(i, 3, "\"\"\"") == 0) {
          in = In::kCode;
          i += 2;
        }
        break;
      case In::kMlLiteral:
        if (t.compare(i, 3, "\'\'\'") == 0) {
          in = In::kCode;
          i += 2;
        }
        break;
    }
  }
}

}  // namespace

Problem ParseProblem(const std::string& toml_text, const std::string& source) {
  RejectNonAsciiOutsideStrings(toml_text, source);
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<int>(e.source().begin.line), "",
                     "invalid TOML: " + std::string(e.description()));
  }
  return ProblemParser(source, root).Parse();
}

Problem LoadProblem(const std::string& path, std::string* text) {
  std::string content = ReadInputFile(path, "problem file", kMaxProblemFileBytes);
  Problem p = ParseProblem(content, path);
  if (text) *text = std::move(content);
  return p;
}

std::string_view ToString(ConstraintSet c) { return NameIn(kConstraintSets, c); }
std::string_view ToString(Aggregate a) { return NameIn(kAggregates, a); }
std::string_view ToString(Normalize n) { return NameIn(kNormalizes, n); }

}  // namespace dobtc
