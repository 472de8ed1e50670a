#pragma once
// simulate --trajectory's CSV (SPEC 9; SPEC 10 for a vehicle; with sensors, SPEC 11, the
// measured signals too): every number with 17 significant digits (t with 10), so that a
// reader gets the doubles back.

#include <string>
#include <vector>

#include "dobtc/rollout.hpp"
#include "dobtc/vehicle_rollout.hpp"

namespace dobtc::api_internal {

/// t,r,xa,xb,U,d,dhat,zeta (and ya,yb with sensors), one row per recorded sample.
std::string ChannelTrajectoryCsv(const std::vector<TrajectoryPoint>& traj, bool sensors);
/// t, the eight states, U_phi..U_h, the rotor speeds and their commands, each channel's r, d,
/// dhat, zeta, saturated (0/1), and with sensors each channel's ya, yb.
std::string VehicleTrajectoryCsv(const std::vector<VehicleTrajectoryPoint>& traj, bool sensors);

}  // namespace dobtc::api_internal
