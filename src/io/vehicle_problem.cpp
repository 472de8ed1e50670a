#include "dobtc/vehicle_problem.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "dobtc/errors.hpp"
#include "dobtc/metrics.hpp"
#include "problem_reader.hpp"

namespace dobtc {
namespace {

using internal::Join;
using internal::Section;
using internal::Show;
using internal::TypeName;
using internal::ValueReader;

constexpr std::pair<RotorMode, std::string_view> kRotorModes[] = {{RotorMode::kMixer, "mixer"},
                                                                  {RotorMode::kNone, "none"}};

std::string RotorModeNames() { return "mixer | none"; }

/// [model] / [plant] keys (kVehicleParameters order).
std::vector<std::string> ParameterKeys() {
  std::vector<std::string> keys;
  for (const VehicleParameterInfo& p : kVehicleParameters) keys.emplace_back(p.key);
  return keys;
}

double ParameterValue(const VehicleParameters& p, const std::string& key) {
  return FindVehicleParameter(key)->Of(p);
}

/// A constant the kernel derives from the parameters that is not a finite number: what it
/// is ("1/m = inf") and the keys it is made of, the one to blame first.
struct NonFinite {
  std::string what;
  std::vector<std::string> keys;
};

/// The first constant the kernel derives from `v` (vehicle_system.hpp: the plant's and the
/// model's) that is not a finite number, or nullopt. Each parameter may be finite and positive
/// while 1/m or l/Ixx overflows (m = 5e-324) or (Iyy - Izz)/Ixx does (Iyy = 1e306).
std::optional<NonFinite> NonFiniteConstant(const VehicleParameters& v) {
  const QuadrotorParameters& p = v.body;
  struct Derived {
    const char* what;
    double value;
    std::vector<std::string> keys;
  };
  const Derived derived[] = {
      {"1/m", 1.0 / p.m, {"m"}},
      {"(Iyy - Izz)/Ixx", p.k1phi(), {"Iyy", "Izz", "Ixx"}},
      {"Jr/Ixx", p.k2phi(), {"Jr", "Ixx"}},
      {"l/Ixx", p.l_phi(), {"l", "Ixx"}},
      {"(Izz - Ixx)/Iyy", p.k1theta(), {"Izz", "Ixx", "Iyy"}},
      {"Jr/Iyy", p.k2theta(), {"Jr", "Iyy"}},
      {"l/Iyy", p.l_theta(), {"l", "Iyy"}},
      {"(Ixx - Iyy)/Izz", p.k1psi(), {"Ixx", "Iyy", "Izz"}},
      {"l/Izz", p.l_psi(), {"l", "Izz"}},
      {"1/(4 k_thrust)", 1.0 / (4.0 * p.k_thrust), {"k_thrust"}},
      {"b_drag/l", p.b_drag / p.l, {"b_drag", "l"}},
      {"l/(4 b_drag)", p.l / (4.0 * p.b_drag), {"l", "b_drag"}},
      {"m g/(4 k_thrust)", p.m * p.g / (4.0 * p.k_thrust), {"m", "g", "k_thrust"}},
      {"1/motor_tau", v.motor_tau > 0.0 ? 1.0 / v.motor_tau : 0.0, {"motor_tau"}},
  };
  for (const Derived& d : derived)
    if (!std::isfinite(d.value)) return NonFinite{std::string(d.what) + " = " + Show(d.value), d.keys};
  return std::nullopt;
}

/// Why a plant's rotor lag cannot be simulated at h, or "": RK4 is unstable on the rotor
/// state Omega' = (Omega_cmd - Omega)/tau for tau < h/2.785 (SPEC 10), so (0, h/2) is refused.
std::string RotorLagProblem(double tau, double h) {
  if (!(tau > 0.0) || tau >= h / 2.0) return "";
  return "a rotor time constant in (0, h/2 = " + Show(h / 2.0) +
         " s) is faster than the RK4 step h = " + Show(h) +
         " s can follow (unstable below about h/2.785: every rollout would diverge); give 0 "
         "(no lag) or at least h/2";
}

/// Builds a VehicleProblem from a parsed document, section by section (SPEC 10).
class VehicleParser {
 public:
  VehicleParser(const std::string& source, const toml::table& root)
      : reader_(source), root_(reader_, "", root) {}

  VehicleProblem Parse() {
    if (root_.Find("sensors"))
      reader_.Fail(root_.LineOf("sensors"), "[sensors]",
                   "is a channel problem's table; a vehicle's sensors are "
                   "[vehicle.<channel>.sensors], and their draws' count and seed "
                   "[vehicle.sensors]");
    root_.AllowOnly({"name", "model", "plant", "simulation", "vehicle", "scenario", "objective",
                     "uncertainty"},
                    "name, [model], [plant], [simulation], [vehicle], [vehicle.<channel>], "
                    "[[scenario]], [objective], [uncertainty]");
    p_.path = reader_.Source();
    ReadName();
    ReadParameters("model", p_.setup.model);
    p_.plant = p_.setup.model;  // [plant] keys default to [model]'s (SPEC 10)
    ReadParameters("plant", p_.plant);
    if (const toml::table* t = SectionTable("simulation"))
      internal::ReadSimulation(Section(reader_, "[simulation] ", *t), p_.setup.sim);
    CheckParameters();
    ReadVehicle();
    ReadScenarioSpecs();
    ReadObjective();
    ReadUncertainty();
    CheckNoiseDraws();
    Expand();
    CheckDraws();
    return std::move(p_);
  }

 private:
  const toml::table* SectionTable(std::string_view name) const {
    return root_.SubTable(name, "[" + std::string(name) + "]");
  }

  void ReadName() { p_.name = internal::ReadProblemName(root_); }

  /// [model] or [plant]: the kVehicleParameters keys, each within its row's bounds.
  void ReadParameters(const char* section, VehicleParameters& out) {
    const toml::table* t = SectionTable(section);
    if (!t) return;
    const Section s(reader_, "[" + std::string(section) + "] ", *t);
    s.AllowOnly(ParameterKeys());
    for (const VehicleParameterInfo& p : kVehicleParameters) {
      const std::string key(p.key);
      const auto x = p.bound == ParameterBound::kNonNegative ? s.NonNegative(key) : s.Positive(key);
      if (!x) continue;
      if (*x > p.max)
        s.Fail(key, "must be <= " + internal::Show(p.max) + " " + std::string(p.unit) +
                        " (" + std::string(p.max_reason) + "; got " + internal::Show(*x) + ")");
      p.Of(out) = *x;
    }
  }

  /// The [model] and [plant] values as a whole, once h is known: every constant the kernel
  /// derives from them finite, and the plant's rotor lag not in (0, h/2) (SPEC 10). A value
  /// [plant] inherits is blamed on its [model] key.
  void CheckParameters() const {
    // The key of `keys` the section sets (its line), else the first one [model] sets, else
    // the first key at the section's line: a value [plant] inherits is [model]'s.
    auto fail = [&](const std::vector<std::string>& keys, const std::string& why, bool plant) {
      for (const char* section : {"plant", "model"}) {
        if (!plant && std::string(section) == "plant") continue;
        if (const toml::table* t = SectionTable(section))
          for (const std::string& k : keys)
            if (const toml::node* n = t->get(k))
              reader_.Fail(internal::LineOf(*n), "[" + std::string(section) + "] " + k, why);
      }
      reader_.Fail(0, std::string(plant ? "[plant] " : "[model] ") + keys.front(), why);
    };
    if (const auto bad = NonFiniteConstant(p_.setup.model))
      fail(bad->keys, bad->what + " is not a finite number: the model cannot be simulated",
           false);
    if (const auto bad = NonFiniteConstant(p_.plant))
      fail(bad->keys, bad->what + " is not a finite number: the plant cannot be simulated", true);
    const double tau = p_.plant.motor_tau;
    if (const std::string why = RotorLagProblem(tau, p_.setup.sim.h); !why.empty())
      fail({"motor_tau"}, why + " (got " + Show(tau) + ")", true);
  }

  /// Every [uncertainty] draw, checked as [plant] is (the draws are made at parse time, from
  /// the file's seed: a draw that overflows, underflows to 0 or lands in (0, h/2) is known
  /// now). InputError at the [uncertainty] key, naming the draw.
  void CheckDraws() const {
    if (!p_.uncertainty) return;
    const toml::table* t = SectionTable("uncertainty");
    const Section s(reader_, "[uncertainty] ", *t);
    const std::size_t n = p_.plants.size();
    for (std::size_t i = 0; i < n; ++i) {
      const VehicleParameters& v = p_.plants[i];
      const std::string draw = "draw #" + std::to_string(i + 1) + " of " + std::to_string(n) +
                               " (seed " + std::to_string(p_.uncertainty->seed) + ") gives ";
      for (const auto& [key, w] : p_.uncertainty->relative) {
        const double x = ParameterValue(v, key);
        const bool may_be_zero = key == "Jr";
        if (!std::isfinite(x) || !(may_be_zero ? x >= 0.0 : x > 0.0))
          s.Fail(key, draw + key + " = " + Show(x) + " (nominal " +
                          Show(ParameterValue(p_.plant, key)) +
                          " (1 +- " + Show(w) + ")): must be finite and " +
                          (may_be_zero ? ">= 0" : "> 0") + "; narrow the half-width or the value");
      }
      if (const std::string why = RotorLagProblem(v.motor_tau, p_.setup.sim.h); !why.empty())
        s.Fail("motor_tau", draw + "motor_tau = " + Show(v.motor_tau) + ": " + why);
      if (const auto bad = NonFiniteConstant(v)) {
        std::string key = UncertainKeyOf(*p_.uncertainty);  // a key this draw varies
        for (auto it = bad->keys.rbegin(); it != bad->keys.rend(); ++it)
          if (s.Find(*it)) key = *it;
        s.Fail(key, draw + bad->what + ": not a finite number, the plant cannot be simulated");
      }
    }
  }

  /// The first key [uncertainty] varies (for a message about a draw as a whole).
  static std::string UncertainKeyOf(const ParameterUncertainty& u) {
    if (!u.relative.empty()) return u.relative.front().first;
    return "motor_tau";
  }

  void ReadVehicle() {
    const toml::table* t = SectionTable("vehicle");
    if (!t)
      reader_.Fail(0, "[vehicle]", "missing (a vehicle problem needs [vehicle.roll], "
                                   "[vehicle.pitch], [vehicle.yaw], [vehicle.altitude])");
    const Section s(reader_, "[vehicle] ", *t);
    std::vector<std::string> allowed{"rotors", "allocation", "observer_input", "sensors"};
    for (int c = 0; c < kVehicleChannels; ++c) allowed.push_back(VehicleChannelName(c));
    s.AllowOnly(allowed, "rotors, allocation, observer_input, [vehicle.sensors], or a channel "
                         "table [vehicle.roll], [vehicle.pitch], [vehicle.yaw], [vehicle.altitude]");
    if (const auto r = s.Choice<RotorMode>("rotors", RotorModeFromString, RotorModeNames()))
      p_.setup.rotors = *r;
    if (const auto a = s.Choice<AllocationMode>(
            "allocation", +[](std::string_view v) { return ValueOf(kAllocationModes, v); },
            NamesOf(kAllocationModes)))
      p_.setup.allocation = *a;
    if (const auto o = s.Choice<ObserverInput>(
            "observer_input", +[](std::string_view v) { return ValueOf(kObserverInputs, v); },
            NamesOf(kObserverInputs)))
      p_.setup.observer_input = *o;
    if (p_.setup.rotors == RotorMode::kNone)
      for (const char* key : {"allocation", "observer_input"})
        if (s.Find(key))
          s.Fail(key, "has no effect with rotors = \"none\" (U acts on the plant directly, "
                      "SPEC 10): remove it or use rotors = \"mixer\"");
    if (const toml::table* st = s.SubTable("sensors", "[vehicle.sensors]")) {
      const Section ss(reader_, "[vehicle.sensors] ", *st);
      ss.AllowOnly({"count", "seed"},
                   "count, seed (the noise draws; each channel's sensors are "
                   "[vehicle.<channel>.sensors])");
      internal::ReadNoiseDraws(ss, &p_.noise);
      noise_line_ = internal::LineOf(*st);
    }
    for (int c = 0; c < kVehicleChannels; ++c) {
      const std::string name = "[vehicle." + VehicleChannelName(c) + "]";
      const toml::table* ct = s.SubTable(VehicleChannelName(c), name);
      if (!ct) {
        // An implicit [vehicle] (only [vehicle.x] headers written) has no line of its own: name
        // the first channel table's.
        int line = internal::LineOf(*t);
        for (const auto& [k, v] : *t)
          if (line <= 0) line = internal::LineOf(v);
        reader_.Fail(line, name,
                     "missing: a vehicle needs all four channels [vehicle.roll], "
                     "[vehicle.pitch], [vehicle.yaw], [vehicle.altitude], each with its "
                     "[vehicle.<channel>.gains]");
      }
      ReadChannel(c, Section(reader_, name + " ", *ct));
    }
  }

  void ReadChannel(int c, const Section& s) {
    const std::string name = "vehicle." + VehicleChannelName(c);
    s.AllowOnly({"F", "Fplus", "reference", "gains", "search", "sensors"},
                "F, Fplus, reference, [" + name + ".gains], [" + name + ".search], [" + name +
                    ".sensors]");
    if (const toml::table* st = s.SubTable("sensors", "[" + name + ".sensors]"))
      p_.setup.sensors[c] = internal::ReadSensors(Section(reader_, "[" + name + ".sensors] ", *st),
                                                  p_.setup.sim, nullptr);
    VehicleChannel& ch = p_.setup.channels[c];
    if (const auto F = internal::ReadF(s)) ch.F = *F;
    if (const auto Fp = s.Pair("Fplus")) ch.Fplus = *Fp;
    ch.reference = Reference::Step(internal::PaperStep(kVehicleChannelOrder[c]));
    if (const toml::node* r = s.Find("reference"))
      ch.reference = internal::ReadReference(reader_, *r, s.Key("reference"));
    const toml::table* g = s.SubTable("gains", "[" + name + ".gains]");
    if (!g)
      reader_.Fail(s.LineOf("gains"), "[" + name + ".gains]",
                   "missing [" + name +
                       ".gains]: the baseline gains delta1, delta2, K, L, Gamma are required");
    p_.baseline.channel[c] = internal::ReadGains(Section(reader_, "[" + name + ".gains] ", *g));
    if (const toml::table* b = s.SubTable("search", "[" + name + ".search]"))
      p_.search[c] = internal::ReadSearch(Section(reader_, "[" + name + ".search] ", *b),
                                          p_.baseline.channel[c].Gamma.size(),
                                          "[" + name + ".gains] Gamma");
  }

  void ReadScenarioSpecs() {
    internal::ReadScenarioList(
        root_,
        "an empty scenario list (add at least one [[scenario]]; one without channel tables is "
        "a rollout with d = 0)",
        kMaxVehicleRollouts, "rollouts", [&](const Section& s) {
          p_.scenario_specs.push_back(ReadScenarioSpec(s));
          return p_.scenario_specs.back().count;
        });
  }

  VehicleScenarioSpec ReadScenarioSpec(const Section& s) const {
    std::vector<std::string> allowed;
    for (int c = 0; c < kVehicleChannels; ++c) allowed.push_back(VehicleChannelName(c));
    allowed.emplace_back("count");
    allowed.emplace_back("seed");
    s.AllowOnly(allowed, "roll, pitch, yaw, altitude (each { family = ..., its parameters }), "
                         "count, seed");
    VehicleScenarioSpec spec;
    spec.line = internal::LineOf(s.Table());
    for (int c = 0; c < kVehicleChannels; ++c) {
      const std::string key = VehicleChannelName(c);
      const toml::node* n = s.Find(key);
      if (!n) continue;
      if (!n->is_table())
        s.Fail(key, "must be a table { family = ..., its parameters } (got " + TypeName(*n) +
                        ")");
      const Section cs(reader_, s.Key(key) + ".", *n->as_table());
      for (const char* k : {"count", "seed"})
        if (cs.Find(k))
          cs.Fail(k, "belongs to the [[scenario]] itself (it draws every channel's ranges "
                     "together), not to one channel");
      spec.channel[c] = internal::ReadScenario(cs);
    }
    if (const auto count = internal::ReadCount(s, kMaxVehicleRollouts)) spec.count = *count;
    if (const auto seed = internal::ReadSeed(s)) spec.seed = *seed;
    return spec;
  }

  void ReadObjective() {
    VehicleObjective& o = p_.objective;
    const toml::table* t = SectionTable("objective");
    if (!t) {
      for (Objective& oc : o.channel) oc.normalize = o.normalize;  // the vehicle's default
      return;
    }
    const Section s(reader_, "[objective] ", *t);
    const std::vector<std::string> metrics = internal::WeightMetricNames();
    std::vector<std::string> allowed = internal::ObjectiveKeys();
    allowed.emplace_back("rotor_sat_limit");
    for (int c = 0; c < kVehicleChannels; ++c) allowed.push_back(VehicleChannelName(c));
    s.AllowOnly(allowed, "a metric (" + Join(metrics) +
                             ") or aggregate, normalize, u_max_limit, tv_limit, "
                             "rotor_sat_limit, or a channel table [objective.roll], ...");
    Objective all;
    all.normalize = o.normalize;  // the vehicle's default
    internal::ReadObjectiveKeys(s, *t, all);
    o.aggregate = all.aggregate;
    o.normalize = all.normalize;
    o.rotor_sat_limit = ReadRotorSatLimit(s);
    for (int c = 0; c < kVehicleChannels; ++c) {
      Objective& oc = o.channel[c];
      oc = all;
      const std::string name = "[objective." + VehicleChannelName(c) + "]";
      const toml::table* ct = s.SubTable(VehicleChannelName(c), name);
      if (!ct) continue;
      const Section cs(reader_, name + " ", *ct);
      std::vector<std::string> callowed = metrics;
      callowed.emplace_back("u_max_limit");
      callowed.emplace_back("tv_limit");
      cs.AllowOnly(callowed, "a metric (" + Join(metrics) + ") or u_max_limit, tv_limit");
      if (auto w = internal::ReadWeights(cs, *ct, name)) oc.weights = std::move(*w);
      if (cs.Find("u_max_limit")) oc.u_max_limit = internal::ReadLimit(cs, "u_max_limit");
      if (cs.Find("tv_limit")) oc.tv_limit = internal::ReadLimit(cs, "tv_limit");
    }
    for (Objective& oc : o.channel) {
      oc.aggregate = o.aggregate;
      oc.normalize = o.normalize;
    }
  }

  /// A share of saturated samples in [0, 1], or "baseline".
  Limit ReadRotorSatLimit(const Section& s) const {
    const char* key = "rotor_sat_limit";
    const toml::node* n = s.Find(key);
    if (!n) return {};
    const std::string expected = "a share of samples in [0, 1] or \"baseline\"";
    if (const auto* str = n->as_string()) {
      if (str->get() != "baseline")
        s.Fail(key, "must be " + expected + " (got \"" + str->get() + "\")");
      return {Limit::Kind::kBaseline, 0.0};
    }
    if (!n->is_number()) s.Fail(key, "must be " + expected + " (got " + TypeName(*n) + ")");
    const double x = reader_.Number(*n, s.Key(key));
    if (!(x >= 0.0 && x <= 1.0)) s.Fail(key, "must be " + expected + " (got " + Show(x) + ")");
    return {Limit::Kind::kValue, x};
  }

  void ReadUncertainty() {
    const toml::table* t = SectionTable("uncertainty");
    if (!t) return;
    const Section s(reader_, "[uncertainty] ", *t);
    if (s.Find("omega_max"))
      s.Fail("omega_max", "has no effect: SPEC 10 clips the rotors at [model] omega_max (the "
                          "controller's own allocation limit), not the plant's");
    std::vector<std::string> allowed = UncertainKeys();
    allowed.emplace_back("count");
    allowed.emplace_back("seed");
    s.AllowOnly(allowed, "a [plant] key (" + Join(UncertainKeys()) + "), count, seed");
    ParameterUncertainty u;
    for (const VehicleParameterInfo& info : kVehicleParameters) {
      const std::string key(info.key);
      if (info.draw != ParameterDraw::kRelative || !s.Find(key)) continue;
      const double w = *s.NonNegative(key);
      // A relative half-width >= 1 would draw a mass, inertia, ... <= 0.
      if (w >= 1.0)
        s.Fail(key, "a relative half-width must be < 1 (" + key + " is drawn in " + key +
                        " (1 +- w) and must stay > 0), got " + Show(w));
      if (w > 0.0) u.relative.emplace_back(key, w);
    }
    if (const toml::node* n = s.Find("motor_tau")) {
      const double tau = p_.plant.motor_tau;
      Range r;
      if (n->is_array()) {
        r = reader_.RangeOf(*n, s.Key("motor_tau"));
        if (r.lo < 0.0)
          s.Fail("motor_tau", "an absolute range [lo, hi] [s] with lo >= 0, got [" +
                                  Show(r.lo) + ", " + Show(r.hi) + "]");
      } else {
        const double w = *s.NonNegative("motor_tau");
        if (tau - w < 0.0)
          s.Fail("motor_tau", "an absolute half-width [s] around [plant] motor_tau = " +
                                  Show(tau) + " must be <= it (a rotor lag is >= 0), got " +
                                  Show(w));
        r = {tau - w, tau + w};
      }
      if (!r.IsPoint()) u.motor_tau = r;
    }
    const auto count = s.Integer("count");
    if (!count) s.Fail("count", "missing (required: the number of plants to draw)");
    if (*count < 1 || *count > kMaxVehicleRollouts)
      s.Fail("count", "must be in 1.." + std::to_string(kMaxVehicleRollouts) + " (got " +
                          std::to_string(*count) + ")");
    u.count = static_cast<int>(*count);
    std::int64_t scenarios = 0;
    for (const VehicleScenarioSpec& spec : p_.scenario_specs) scenarios += spec.count;
    if (scenarios * *count > kMaxVehicleRollouts)
      s.Fail("count", std::to_string(*count) + " plants x " + std::to_string(scenarios) +
                          " scenarios = " + std::to_string(scenarios * *count) +
                          " rollouts, more than the " + std::to_string(kMaxVehicleRollouts) +
                          " allowed");
    if (const auto seed = internal::ReadSeed(s)) u.seed = *seed;
    p_.uncertainty = std::move(u);
  }

  /// The sizes were checked while reading; now the lists are built.
  void Expand() {
    for (const VehicleScenarioSpec& spec : p_.scenario_specs)
      for (VehicleScenario& s : SampleVehicleScenarios(spec)) p_.scenarios.push_back(s);
    p_.plants = p_.uncertainty ? DrawPlants(p_.plant, *p_.uncertainty)
                               : std::vector<VehicleParameters>{p_.plant};
  }

  /// scenarios x plants x noise draws within the rollout cap (SPEC 11 draws multiply).
  void CheckNoiseDraws() const {
    if (!p_.setup.HasSensors()) return;
    std::int64_t scenarios = 0;
    for (const VehicleScenarioSpec& spec : p_.scenario_specs) scenarios += spec.count;
    const std::int64_t plants = p_.uncertainty ? p_.uncertainty->count : 1;
    const std::int64_t total = scenarios * plants * p_.noise.count;
    if (total > kMaxVehicleRollouts)
      reader_.Fail(noise_line_, "[vehicle.sensors] count",
                   std::to_string(scenarios) + " scenarios x " + std::to_string(plants) +
                       " plants x " + std::to_string(p_.noise.count) + " noise draws = " +
                       std::to_string(total) + " rollouts, more than the " +
                       std::to_string(kMaxVehicleRollouts) + " allowed");
  }

  ValueReader reader_;
  Section root_;
  VehicleProblem p_;
  int noise_line_ = 0;
};

}  // namespace

std::string_view ToString(RotorMode r) {
  for (const auto& [v, s] : kRotorModes)
    if (v == r) return s;
  return "?";
}

std::optional<RotorMode> RotorModeFromString(std::string_view s) {
  for (const auto& [v, n] : kRotorModes)
    if (n == s) return v;
  return std::nullopt;
}

const std::vector<std::string>& UncertainKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const VehicleParameterInfo& p : kVehicleParameters)
      if (p.draw != ParameterDraw::kNone) k.emplace_back(p.key);
    return k;
  }();
  return keys;
}

std::vector<VehicleParameters> DrawPlants(const VehicleParameters& nominal,
                                          const ParameterUncertainty& u) {
  std::vector<VehicleParameters> out;
  if (u.count < 1) return out;
  out.reserve(static_cast<std::size_t>(u.count));
  SplitMix64 rng(u.seed);
  for (int i = 0; i < u.count; ++i) {
    VehicleParameters p = nominal;
    for (const VehicleParameterInfo& info : kVehicleParameters) {
      if (info.draw == ParameterDraw::kAbsolute) {  // motor_tau: lo + (hi - lo) U
        if (u.motor_tau) info.Of(p) = u.motor_tau->lo + (u.motor_tau->hi - u.motor_tau->lo) *
                                                            rng.Uniform();
        continue;
      }
      if (info.draw != ParameterDraw::kRelative) continue;
      for (const auto& [k, w] : u.relative) {
        if (k != info.key || w == 0.0) continue;
        info.Of(p) = info.Of(nominal) * (1.0 + w * (2.0 * rng.Uniform() - 1.0));
      }
    }
    out.push_back(p);
  }
  return out;
}

std::vector<VehicleScenario> SampleVehicleScenarios(const VehicleScenarioSpec& spec) {
  std::vector<VehicleScenario> out(static_cast<std::size_t>(spec.count));
  SplitMix64 seeds(spec.seed);
  for (int c = 0; c < kVehicleChannels; ++c) {
    const std::uint64_t seed = seeds.Next();  // drawn for every channel, so c's stream is fixed
    if (!spec.channel[c]) continue;
    ScenarioSpec s = *spec.channel[c];
    s.count = spec.count;
    s.seed = seed;
    const std::vector<Disturbance> d = SampleScenarios(s);
    for (std::size_t i = 0; i < out.size(); ++i) out[i].channel[c] = d[i];
  }
  return out;
}

Problem VehicleProblem::ChannelView(int c) const {
  Problem p;
  p.name = name + "/" + VehicleChannelName(c);
  p.path = path;
  p.params = setup.model.body;
  p.channel = kVehicleChannelOrder[c];
  p.F = setup.channels[c].F;
  p.Fplus = setup.channels[c].Fplus;
  p.reference = setup.channels[c].reference;
  p.sim = setup.sim;
  p.sensors = setup.sensors[c];  // D3 and the D1/D2 notes of check need the channel's sensors
  p.noise = noise;
  for (const VehicleScenarioSpec& s : scenario_specs)
    if (s.channel[c]) p.scenario_specs.push_back(*s.channel[c]);
  for (const VehicleScenario& s : scenarios) p.scenarios.push_back(s.channel[c].value_or(Disturbance{}));
  p.baseline = baseline.channel[c];
  if (search[c]) p.search = *search[c];
  p.objective = objective.channel[c];
  return p;
}

VehicleProblem ParseVehicleProblem(const std::string& toml_text, const std::string& source) {
  const toml::table root = internal::ParseToml(toml_text, source);
  return VehicleParser(source, root).Parse();
}

VehicleProblem LoadVehicleProblem(const std::string& path) {
  return ParseVehicleProblem(internal::ReadProblemText(path), path);
}

AnyProblem ParseAnyProblem(const std::string& toml_text, const std::string& source) {
  const toml::table root = internal::ParseToml(toml_text, source);
  if (root.contains("vehicle")) return VehicleParser(source, root).Parse();
  return ParseProblem(toml_text, source);
}

AnyProblem LoadAnyProblem(const std::string& path, std::string* text) {
  std::string content = internal::ReadProblemText(path);
  AnyProblem p = ParseAnyProblem(content, path);
  if (text) *text = std::move(content);
  return p;
}

}  // namespace dobtc
