#pragma once
/// \file rollout_farm.hpp
/// Every rank simulates (issue 19): the rollouts of a batch (the lanes of one EvaluateMany:
/// gain sets x scenarios x plants x noise draws) are split over the ranks of the run
/// (cluster.hpp) by a fixed rule of their index, and their metrics come back to rank 0 in index
/// order, where the evaluators reduce them exactly as they do on one rank. Lane i of L goes to
/// rank r = the one with floor(r L / N) <= i < floor((r + 1) L / N) (N ranks: contiguous
/// blocks, so a rank's packs keep the lanes of one noise draw together). The batch kernels give
/// every lane the same bits whatever its pack neighbours, path or thread count (batch.hpp), so
/// the metrics, and everything made of them (summary.json, gains.json, history.csv, the
/// journal), are bit for bit the same for any number of ranks and threads.
///
/// Rank 0 owns the farms: a ChannelFarm or VehicleFarm (one per evaluator: the setup, the
/// disturbances or scenarios and plants it simulates, sent to every rank once when it is made,
/// forgotten when the last copy goes) runs a batch's lanes. The other ranks serve in
/// ServeRolloutRequests until rank 0 ends the run with EndRolloutService(status). With one
/// rank a farm simply runs the kernel (SimulateLanes, SimulateVehicleLanes).
///
/// Rank 0 makes every call from the thread that started the run (cluster.hpp).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dobtc/batch.hpp"
#include "dobtc/simulation.hpp"
#include "dobtc/vehicle.hpp"
#include "dobtc/vehicle_case.hpp"
#include "dobtc/vehicle_rollout.hpp"
#include "dobtc/vehicle_runs.hpp"

namespace dobtc {

/// The lanes SimulateBatch runs: every (gain set g, disturbance s, noise draw r), lane
/// (g S + s) R + r.
std::vector<BatchLane> BatchLanes(std::size_t gains, std::size_t disturbances,
                                  const std::vector<std::uint64_t>& noise_keys);

/// Lanes [first, last) of `lanes` that rank `rank` of `ranks` simulates (the rule above).
void LaneBlock(std::size_t lanes, int rank, int ranks, std::size_t* first, std::size_t* last);

/// What the farms did at this rank (rank 0's view): batches, lanes, and per batch the wall time
/// of the call, the simulation time of its slowest rank (the critical path), and the bytes
/// moved between the ranks; communication = wall - simulation.
struct FarmStats {
  long batches = 0;
  long long lanes = 0;
  double wall_seconds = 0;        ///< inside Run, summed over the batches
  double simulate_seconds = 0;    ///< the slowest rank's simulation per batch, summed
  double own_simulate_seconds = 0;  ///< rank 0's own share, summed
  long long bytes = 0;            ///< requests to the workers + their results
};
FarmStats GetFarmStats();

class ChannelFarm {
 public:
  ChannelFarm(const LoopSetup& setup, const std::vector<Disturbance>& disturbances, int threads);
  /// SimulateLanes(setup, gains, disturbances, lanes) spread over the ranks: result[i] for
  /// lanes[i], the same bits. Throws what SimulateLanes throws (the first rank's error).
  std::vector<Metrics> Run(const std::vector<Gains>& gains,
                           const std::vector<BatchLane>& lanes) const;
  int Threads() const { return threads_; }

 private:
  struct Data;
  std::shared_ptr<const Data> data_;
  int threads_;
};

class VehicleFarm {
 public:
  VehicleFarm(const VehicleSetup& setup, const std::vector<VehicleParameters>& plants,
              const std::vector<VehicleScenario>& scenarios, int threads);
  /// A farm of `problem`'s setup, plants and scenarios (a VehicleProblem is a VehicleCase).
  VehicleFarm(const VehicleCase& problem, int threads);
  /// SimulateVehicleLanes spread over the ranks: result[i] for lanes[i], the same bits.
  std::vector<VehicleMetrics> Run(const std::vector<VehicleGains>& gains,
                                  const std::vector<VehicleLane>& lanes) const;
  /// Run as ForEachVehicleRollout's and CheckVehicle's runner (vehicle_runs.hpp); the farm
  /// must outlive it.
  VehicleLaneRunner Runner() const;
  int Threads() const { return threads_; }

 private:
  struct Data;
  std::shared_ptr<const Data> data_;
  int threads_;
};

/// Rank 0: every rank reads `path` and compares its text with `text` (rank 0's), so that ranks
/// that see different problem files (a stale copy on a node) are found before any work.
/// Throws InputError naming the path and the first rank that differs or cannot read it.
void CheckSameFileOnEveryRank(const std::string& path, const std::string& text);

/// The ranks other than 0: serve rank 0's requests (contexts, lanes, file checks) until it ends
/// the run; returns the exit status it ended with. An error of this rank's own (out of memory,
/// a lane the kernel refuses) goes back to rank 0 with the results, which throws it there.
int ServeRolloutRequests();
/// Rank 0, once, at the end (any exit status): the workers leave ServeRolloutRequests with
/// `status`. Later farm calls run on rank 0 alone.
void EndRolloutService(int status);

}  // namespace dobtc
