// The 32 paper presets (Tables 2-5, sgn and sat columns, K = 25) against the metrics of an
// independent implementation of SPEC 1-6 (tests/support/paper-presets.json, copied from
// shared/reference). The reference allows 1e-6 relative with sat and 1e-4 with sgn (1e-2 for
// tv_per_s), for implementations whose rounding differs; SPEC asks for about 1e-9. This
// kernel agrees to 2.5e-11 (sat) and 6e-12 (sgn) relative (measured), so the test holds it
// to SPEC's 1e-9 (1e-8 for sgn, whose chattering amplifies any rounding change).

#include <cmath>

#include <gtest/gtest.h>

#include "dobtc/batch.hpp"
#include "support/closed_loop_fixtures.hpp"

namespace dobtc {
namespace {

TEST(PaperPresets, ReproduceTheIndependentImplementation) {
  const nlohmann::json ref = testing::LoadPaperPresets();
  ASSERT_EQ(ref["cases"].size(), 32u);
  int checked = 0;
  for (const auto& c : ref["cases"]) {
    const std::string channel = c["channel"], family = c["family"], sw = c["switch"];
    const LoopSetup setup = testing::PaperSetup(*ChannelFromString(channel), c["reference"],
                                                *SwitchFunctionFromString(sw));
    const auto& g = c["gains"];
    const Gains gains = testing::MakeGains(g["delta1"], g["delta2"], g["K"], g["L"],
                                           g["Gamma"].get<std::vector<double>>());
    const Disturbance d = testing::DisturbanceFromJson(family, c["disturbance"]);
    const Metrics m = SimulateBatch(setup, {gains}, {d}, BatchOptions{2, false})[0];
    const std::string what = channel + "-" + family + "-" + sw;
    ASSERT_FALSE(m.diverged) << what;
    for (const auto& [name, value] : c["metrics"].items()) {
      const double expected = value.get<double>();
      const double rel = sw == "sat" ? 1e-9 : 1e-8;
      ASSERT_TRUE(MetricFromString(name).has_value()) << name;
      EXPECT_NEAR(m.Get(*MetricFromString(name)), expected, rel * std::fabs(expected)) << what << " " << name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 32 * 8);
}

}  // namespace
}  // namespace dobtc
