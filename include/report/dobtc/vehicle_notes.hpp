#pragma once
/// \file vehicle_notes.hpp
/// The notes `check` and `simulate` print for a vehicle problem beside its criteria (SPEC 10).

#include <string>

#include "dobtc/reference.hpp"

namespace dobtc {

/// Says plainly whether the altitude reference climbs or descends (SPEC 10: eq. (1) as printed
/// has x8' = g - (U_h/m) cos x1 cos x3, so h is positive downwards and h = +25 m is a descent).
std::string AltitudeReferenceNote(const Reference& r);

}  // namespace dobtc
