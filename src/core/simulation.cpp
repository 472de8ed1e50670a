#include "dobtc/simulation.hpp"

namespace dobtc {

LoopSetup MakeLoopSetup(const QuadrotorParameters& params, Channel channel,
                        const std::array<double, 2>& F,
                        const std::optional<std::array<double, 2>>& Fplus,
                        const Reference& reference, const SimulationOptions& sim,
                        const SensorSpec& sensors) {
  LoopSetup setup;
  setup.model = MakeChannelModel(params, channel, F);
  if (Fplus) {  // a stated F+ replaces the pseudo-inverse (check C5 reports it)
    setup.model.Fp1 = (*Fplus)[0];
    setup.model.Fp2 = (*Fplus)[1];
    setup.model.fplus_stated = true;
  }
  setup.reference = reference;
  setup.sim = sim;
  setup.sensors = sensors;
  return setup;
}

}  // namespace dobtc
