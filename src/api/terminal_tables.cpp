// The terminal tables of simulate and check (terminal_tables.hpp).

#include "terminal_tables.hpp"

#include <cstdio>

#include "dobtc/criterion_notes.hpp"
#include "dobtc/format.hpp"
#include "dobtc/json_io.hpp"
#include "dobtc/check_report.hpp"
#include "dobtc/vehicle_check_json.hpp"
#include "dobtc/vehicle_notes.hpp"

namespace dobtc::api_internal {

std::string Spec6Columns() {
  std::string out;
  char buf[64];
  for (const MetricInfo& info : kMetrics) {
    if (!info.spec6) continue;
    std::snprintf(buf, sizeof buf, " %11s", std::string(info.name).c_str());
    out += buf;
  }
  return out;
}

std::string Spec6Values(const Metrics& m) {
  std::string out;
  char buf[64];
  for (const MetricInfo& info : kMetrics) {
    if (!info.spec6) continue;
    std::snprintf(buf, sizeof buf, " %11.4e", m.*info.value);
    out += buf;
  }
  return out;
}

std::string MetricsTable(const Problem& problem, const std::vector<Metrics>& metrics) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s: %s channel, %s, %s quadrature, h = %g s, T = %g s\n",
                problem.name.c_str(), std::string(ToString(problem.channel)).c_str(),
                std::string(ToString(problem.sim.switch_function)).c_str(),
                std::string(ToString(problem.sim.quadrature)).c_str(), problem.sim.h,
                problem.sim.T);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-4s %-10s", "#", "family");
  out += buf + Spec6Columns() + "\n";
  // With noise draws (SPEC 11) one row per rollout, "#" = scenario:draw.
  const std::size_t R = problem.Draws();
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const Metrics& m = metrics[i];
    const std::string fam(ToString(problem.scenarios[i / R].family));
    const std::string index = problem.sensors.Active()
                                  ? std::to_string(i / R) + ":" + std::to_string(i % R)
                                  : std::to_string(i);
    if (m.diverged) {
      std::snprintf(buf, sizeof buf, "%-4s %-10s DIVERGED at t = %.4f s\n", index.c_str(),
                    fam.c_str(), m.diverged_at);
    } else {
      std::snprintf(buf, sizeof buf, "%-4s %-10s", index.c_str(), fam.c_str());
      out += buf + Spec6Values(m) + "\n";
      continue;
    }
    out += buf;
  }
  return out;
}

namespace {

std::string ScenarioLine(const VehicleScenario& s) {
  std::string out;
  for (int c = 0; c < kVehicleChannels; ++c)
    if (s.channel[c])
      out += (out.empty() ? "" : ", ") + VehicleChannelName(c) + " " +
             std::string(ToString(s.channel[c]->family));
  return out.empty() ? "no disturbance" : out;
}

std::string MetricRows(const std::array<Metrics, kVehicleChannels>& m, const char* suffix = "") {
  std::string out;
  char buf[64];
  for (int c = 0; c < kVehicleChannels; ++c) {
    std::snprintf(buf, sizeof buf, "  %-14s", (VehicleChannelName(c) + suffix).c_str());
    out += buf + Spec6Values(m[c]) + "\n";
  }
  return out;
}

std::string MetricHeader() {
  char buf[64];
  std::snprintf(buf, sizeof buf, "  %-14s", "channel");
  return buf + Spec6Columns() + "\n";
}

std::string RolloutTable(const VehicleMetrics& m) {
  if (m.diverged) return "  DIVERGED at t = " + FormatFixed(m.diverged_at, 4) + " s\n";
  std::string out = MetricHeader() + MetricRows(m.channel);
  out += "  vehicle: rotor_sat_frac " + FormatFixed(m.rotor_sat_frac, 4) + ", omega_peak " +
         FormatFixed(m.omega_peak, 1) + " rad/s, max |roll| " + FormatFixed(m.roll_max_abs, 4) +
         " rad, max |pitch| " + FormatFixed(m.pitch_max_abs, 4) + " rad (C6 " +
         (HoldsC6(m) ? "holds" : "BROKEN") + ")\n";
  return out;
}

std::string SummaryTable(const VehicleDrawSummary& s, bool noise_draws) {
  std::string out =
      "  over " + std::to_string(s.rollouts) + " rollouts (scenarios x plants" +
      (noise_draws ? " x noise draws" : "") + "): " + std::to_string(s.diverged) + " diverged (" +
      FormatFixed(100.0 * static_cast<double>(s.diverged) / static_cast<double>(s.rollouts), 1) +
      "%), " + std::to_string(s.c6_broken) + " broke C6 (" +
      FormatFixed(100.0 * static_cast<double>(s.c6_broken) / static_cast<double>(s.rollouts), 1) +
      "%)\n";
  if (s.diverged == s.rollouts) return out;
  out += "  the rest: mean and worst of each metric\n" + MetricHeader();
  out += MetricRows(s.mean, " mean");
  out += MetricRows(s.worst, " worst");
  out += "  vehicle: rotor_sat_frac mean " + FormatFixed(s.rotor_sat_mean, 4) + ", worst " +
         FormatFixed(s.rotor_sat_worst, 4) + "; omega_peak mean " +
         FormatFixed(s.omega_peak_mean, 1) + ", worst " + FormatFixed(s.omega_peak_worst, 1) +
         " rad/s; worst max |roll|, |pitch| " + FormatFixed(s.attitude_worst, 4) + " rad\n";
  return out;
}

}  // namespace

std::string VehicleHeader(const VehicleProblem& p) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: vehicle (SPEC 10), %s rotors, %s, %s quadrature, h = %g s, T = %g s; "
                "%zu scenario(s) x %zu plant(s)\n",
                p.name.c_str(), std::string(ToString(p.setup.rotors)).c_str(),
                std::string(ToString(p.setup.sim.switch_function)).c_str(),
                std::string(ToString(p.setup.sim.quadrature)).c_str(), p.setup.sim.h,
                p.setup.sim.T, p.scenarios.size(), p.plants.size());
  return buf;
}

std::string VehicleSimulateText(const VehicleProblem& p, const std::vector<VehicleMetrics>& rollouts,
                                const VehicleDrawSummary& summary) {
  const std::size_t P = p.plants.size(), R = p.Draws();
  const bool robust = p.uncertainty.has_value();
  std::string out = VehicleHeader(p);
  if (!robust && R == 1) {
    for (std::size_t s = 0; s < p.scenarios.size(); ++s)
      out += "scenario " + std::to_string(s) + " (" + ScenarioLine(p.scenarios[s]) + ")\n" +
             RolloutTable(rollouts[s]);
  } else {
    std::string what;
    if (robust)
      what = "plant draws ([uncertainty], " + std::to_string(P) + " plants, seed " +
             std::to_string(p.uncertainty->seed) + ")";
    if (R > 1)
      what += (what.empty() ? "" : " x ") + std::string("noise draws ([vehicle.sensors], ") +
              std::to_string(R) + " draws, seed " + std::to_string(p.noise.seed) + ")";
    out += what + ":\n" + SummaryTable(summary, R > 1);
  }
  out += "note: " + AltitudeReferenceNote(p.setup.channels[3].reference) + "\n";
  return out;
}

std::string VehicleCheckTable(const VehicleProblem& p, const VehicleGains& g,
                              const VehicleStabilityReport& r) {
  std::string out = VehicleHeader(p);
  std::string failed;
  for (int c = 0; c < kVehicleChannels; ++c) {
    out += "  " + VehicleChannelName(c) + ": " + GainsText(g.channel[c]) + "\n";
    out += CriteriaRows(r.channel[c].criteria, "    ");
    if (const std::string n = SampledLoopSkippedNote(r.channel[c]); !n.empty())
      out += "    " + n + "\n";
    for (const Criterion& k : r.channel[c].criteria)
      if (!k.holds) failed += (failed.empty() ? "" : ", ") + VehicleChannelName(c) + " " + std::string(k.Name());
  }
  out += "  vehicle (coupled eq. (1), " + std::string(ToString(p.setup.rotors)) + " rotors):\n";
  out += CriteriaRows({r.c6}, "    ");
  if (!r.c6.holds) failed += (failed.empty() ? "" : ", ") + std::string("vehicle C6");
  out += "    rotor saturation: " + FormatPercent(r.draws.rotor_sat_mean) +
         " of samples on average, " + FormatPercent(r.draws.rotor_sat_worst) + " worst over " +
         std::to_string(r.draws.rollouts) + " rollout(s); omega_peak " +
         FormatFixed(r.draws.omega_peak_worst, 1) + " rad/s (omega_max " +
         FormatNumber(p.setup.model.omega_max) + ")\n";
  out += "    note: " + AltitudeReferenceNote(p.setup.channels[3].reference) + "\n";
  if (const std::string n = PlantOmegaMaxNote(p); !n.empty()) out += "    note: " + n + "\n";
  out += failed.empty() ? "  all criteria hold\n" : "  FAILS: " + failed + "\n";
  return out;
}

}  // namespace dobtc::api_internal
