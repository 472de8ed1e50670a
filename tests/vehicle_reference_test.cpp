// The reference cases of SPEC 10 (tests/support/vehicle-cases.json, copied from the independent
// implementation's output) through the whole input path: the TOML text -> ParseVehicleProblem
// -> SimulateVehicleProblem (the batch kernel) -> the metrics, which must match.

#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dobtc/vehicle_problem.hpp"
#include "dobtc/vehicle_runs.hpp"

namespace dobtc {
namespace {

// SPEC's contract: an independent implementation of the same discretisation agrees to about
// 1e-9 relative. The floor covers metrics that are sums of ~1e4 terms near zero.
constexpr double kRelative = 1e-9;
constexpr double kAbsolute = 1e-12;

void ExpectClose(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, kAbsolute + kRelative * std::fabs(expected)) << what;
}

TEST(VehicleReferenceCases, LoaderAndKernelReproduceTheIndependentMetrics) {
  std::ifstream in(std::string(DOBTC_SOURCE_DIR) + "/tests/support/vehicle-cases.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json cases = nlohmann::json::parse(in)["cases"];
  for (auto it = cases.begin(); it != cases.end(); ++it) {
    SCOPED_TRACE(it.key());
    const VehicleProblem p =
        ParseVehicleProblem(it.value()["toml"].get<std::string>(), it.key() + ".toml");
    for (int threads : {1, 2}) {
      const std::vector<VehicleMetrics> m = SimulateVehicleProblem(p, {p.baseline}, threads);
      ASSERT_EQ(m.size(), 1u);
      const nlohmann::json& e = it.value()["expected"];
      EXPECT_EQ(m[0].diverged, e["diverged"].get<bool>());
      ExpectClose(m[0].rotor_sat_frac, e["rotor_sat_frac"], "rotor_sat_frac");
      ExpectClose(m[0].omega_peak, e["omega_peak"], "omega_peak");
      ExpectClose(m[0].roll_max_abs, e["roll_max_abs"], "roll_max_abs");
      ExpectClose(m[0].pitch_max_abs, e["pitch_max_abs"], "pitch_max_abs");
      for (int c = 0; c < kVehicleChannels; ++c) {
        const std::string ch(ToString(kVehicleChannelOrder[c]));
        for (auto mt = e["channels"][ch].begin(); mt != e["channels"][ch].end(); ++mt)
          ExpectClose(m[0].channel[c].Get(MetricFromString(mt.key()).value()), mt.value(), ch + "." + mt.key());
      }
    }
  }
}

}  // namespace
}  // namespace dobtc
