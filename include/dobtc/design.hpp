#pragma once
/// \file design.hpp
/// A design: what `tune` searches, the gains of every channel a problem tunes, in a fixed
/// order. A channel problem (SPEC 8) has one entry; a vehicle problem (SPEC 10) four, in the
/// order roll, pitch, yaw, altitude. The search stages (tuner.hpp) see only designs and a
/// PointEvaluator (objective.hpp), never what a channel is.

#include <vector>

#include "dobtc/gains.hpp"

namespace dobtc {

/// design[c] = the gains of channel c.
using Design = std::vector<Gains>;

}  // namespace dobtc
