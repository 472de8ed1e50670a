#include "dobtc/vehicle_case.hpp"

#include "dobtc/noise.hpp"

namespace dobtc {

std::vector<std::uint64_t> VehicleCase::NoiseKeys() const {
  return NoiseDrawKeys(noise, Draws());
}

LoopSetup VehicleCase::ChannelSetup(int c) const {
  const VehicleChannel& ch = setup.channels[c];
  return MakeLoopSetup(setup.model.body, kVehicleChannelOrder[c], ch.F, ch.Fplus, ch.reference,
                       setup.sim, setup.sensors[c]);
}

}  // namespace dobtc
