#pragma once
/// \file vehicle_stability.hpp
/// `check` on a vehicle problem (SPEC 7, 10): per channel the criteria that need no simulation
/// (C1-C5, D1, D2, from each channel's gains on its decoupled loop VehicleCase::ChannelSetup,
/// stability.hpp's code), and C6 (Assumption 3) on the vehicle's own trajectories over every
/// scenario x plant, plus the rotor saturation share. (What the altitude reference means, h
/// positive downwards, is the report layer's AltitudeReferenceNote, vehicle_notes.hpp.)

#include <array>
#include <string>

#include "dobtc/stability.hpp"
#include "dobtc/vehicle_case.hpp"
#include "dobtc/vehicle_runs.hpp"

namespace dobtc {

struct VehicleStabilityReport {
  std::array<StabilityReport, kVehicleChannels> channel;  ///< C1-C5, D1, D2 each
  Criterion c6;                  ///< max |roll|, |pitch| < pi/2 over every vehicle rollout
  VehicleDrawSummary draws;      ///< the rollouts C6 read (saturation share, omega peak, ...)
  bool AllHold() const;
};

/// C6 from vehicle rollouts (value = the largest max(|roll|, |pitch|) [rad], margin pi/2 - it;
/// -inf if a rollout diverged; detail: the rollouts, T, rotors, the first diverged scenario and
/// plant, for the note, criterion_notes.hpp).
Criterion VehicleAttitudeCriterion(const std::vector<VehicleMetrics>& rollouts,
                                   const VehicleCase& problem);

/// The criteria of every channel and C6 over every rollout (streamed: ForEachVehicleRollout,
/// through `run` when it is given: the rollouts spread over the ranks of a run).
VehicleStabilityReport CheckVehicle(const VehicleCase& problem, const VehicleGains& gains,
                                    int threads, const VehicleLaneRunner& run = {});

}  // namespace dobtc
