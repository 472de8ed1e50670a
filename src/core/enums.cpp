#include "dobtc/enums.hpp"

#include <array>
#include <utility>

#include "dobtc/disturbance.hpp"

namespace dobtc {
namespace {

template <typename E, std::size_t N>
using Table = std::array<std::pair<E, std::string_view>, N>;

constexpr Table<Channel, 4> kChannels{{{Channel::kRoll, "roll"},
                                       {Channel::kPitch, "pitch"},
                                       {Channel::kYaw, "yaw"},
                                       {Channel::kAltitude, "altitude"}}};
constexpr Table<Quadrature, 4> kQuadratures{{{Quadrature::kSimpson, "simpson"},
                                             {Quadrature::kSimpsonWindow, "simpson-window"},
                                             {Quadrature::kTrapezoid, "trapezoid"},
                                             {Quadrature::kEuler, "euler"}}};
constexpr Table<SwitchFunction, 3> kSwitches{{{SwitchFunction::kSgn, "sgn"},
                                              {SwitchFunction::kSat, "sat"},
                                              {SwitchFunction::kTanh, "tanh"}}};
// The families' names come from their table (disturbance.hpp), where a family is defined.
template <std::size_t... I>
constexpr Table<Family, sizeof...(I)> FamilyNameTable(std::index_sequence<I...>) {
  return {{{kFamilyTable[I].family, kFamilyTable[I].name}...}};
}
constexpr auto kFamilies = FamilyNameTable(std::make_index_sequence<kFamilyTable.size()>{});

template <typename E, std::size_t N>
std::string_view Name(const Table<E, N>& t, E e) {
  for (const auto& [v, s] : t)
    if (v == e) return s;
  return "?";
}
template <typename E, std::size_t N>
std::optional<E> Parse(const Table<E, N>& t, std::string_view s) {
  for (const auto& [v, n] : t)
    if (n == s) return v;
  return std::nullopt;
}
template <typename E, std::size_t N>
std::string Names(const Table<E, N>& t) {
  std::string out;
  for (const auto& [v, n] : t) {
    if (!out.empty()) out += " | ";
    out += n;
  }
  return out;
}

}  // namespace

std::string_view ToString(Channel c) { return Name(kChannels, c); }
std::string_view ToString(Quadrature q) { return Name(kQuadratures, q); }
std::string_view ToString(SwitchFunction s) { return Name(kSwitches, s); }
std::string_view ToString(Family f) { return Name(kFamilies, f); }
std::optional<Channel> ChannelFromString(std::string_view s) { return Parse(kChannels, s); }
std::optional<Quadrature> QuadratureFromString(std::string_view s) { return Parse(kQuadratures, s); }
std::optional<SwitchFunction> SwitchFunctionFromString(std::string_view s) {
  return Parse(kSwitches, s);
}
std::optional<Family> FamilyFromString(std::string_view s) { return Parse(kFamilies, s); }
std::string ChannelNames() { return Names(kChannels); }
std::string QuadratureNames() { return Names(kQuadratures); }
std::string SwitchFunctionNames() { return Names(kSwitches); }
std::string FamilyNames() { return Names(kFamilies); }

}  // namespace dobtc
