// libFuzzer target: the problem-file parser (SPEC 8 and the vehicle form of SPEC 10) and everything a command does with a
// parsed problem before (and, for tiny problems, during) simulation. Any input must end in a
// Problem or an InputError of one line; any other exception, a crash or a sanitizer report is
// a finding. Built with -DDOBTC_BUILD_FUZZERS=ON (clang, the `fuzz` preset); replayed over the
// saved corpus by the normal test suite (fuzz.replay.problem).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <variant>

#include "dobtc/batch.hpp"
#include "dobtc/errors.hpp"
#include "dobtc/problem.hpp"
#include "dobtc/rollout.hpp"
#include "dobtc/stability.hpp"
#include "dobtc/vehicle_problem.hpp"
#include "dobtc/vehicle_stability.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;  // problem files are small; the size cap is tested elsewhere
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const dobtc::AnyProblem any = dobtc::ParseAnyProblem(text, "fuzz.toml");
    if (const auto* p = std::get_if<dobtc::Problem>(&any)) {  // a channel problem (SPEC 8)
      const dobtc::LoopSetup setup = p->Setup();
      dobtc::ValidateRolloutInputs(setup, p->baseline);
      (void)dobtc::CheckGains(setup, p->baseline);
      // Tiny problems also run the kernel (hostile numbers in the loop: UBSan's float checks).
      if (setup.sim.Steps() <= 200 && p->scenarios.size() <= 4)
        (void)dobtc::SimulateBatch(setup, {p->baseline}, p->scenarios,
                                   dobtc::BatchOptions{1, false});
    } else {  // a vehicle problem (SPEC 10): per-channel criteria, tiny ones simulated (C6)
      const auto& v = std::get<dobtc::VehicleProblem>(any);
      if (v.setup.sim.Steps() <= 200 && v.RolloutCount() <= 4)
        (void)dobtc::CheckVehicle(v, v.baseline, 1);
    }
  } catch (const dobtc::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();  // one line
  } catch (const std::invalid_argument&) {
    // the library's own validation (exit 2 in the CLI)
  }
  return 0;
}
