#pragma once
/// \file enums.hpp
/// The discrete choices of a problem (SPEC 8), each with ToString / FromString used by both the
/// problem parser and the CLI, so that the spelling lives in exactly one place.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dobtc {

/// Quadrotor channel (SPEC 1): roll (x1, x2), pitch (x3, x4), yaw (x5, x6), altitude (x7, x8).
enum class Channel { kRoll, kPitch, kYaw, kAltitude };

/// Rule for the observer's integrals g_j (SPEC 3).
enum class Quadrature { kSimpson, kSimpsonWindow, kTrapezoid, kEuler };

/// Switching function s(zeta) of the reaching law (SPEC 4).
enum class SwitchFunction { kSgn, kSat, kTanh };

/// Disturbance family (SPEC 2, Assumption 1).
enum class Family { kConstant, kRamp, kParabolic, kChirp };

std::string_view ToString(Channel c);
std::string_view ToString(Quadrature q);
std::string_view ToString(SwitchFunction s);
std::string_view ToString(Family f);

std::optional<Channel> ChannelFromString(std::string_view s);
std::optional<Quadrature> QuadratureFromString(std::string_view s);
std::optional<SwitchFunction> SwitchFunctionFromString(std::string_view s);
std::optional<Family> FamilyFromString(std::string_view s);

/// "a | b | c": the accepted spellings, for error messages and --help.
std::string ChannelNames();
std::string QuadratureNames();
std::string SwitchFunctionNames();
std::string FamilyNames();

}  // namespace dobtc
