#include "dobtc/search_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dobtc {

namespace {
constexpr double kLogSpanRatio = 100.0;  // two decades or more: search in log space
}

SearchSpace01::SearchSpace01(const SearchSpace& s, const Gains& baseline) {
  baseline_.push_back(baseline);
  AddChannel("", 0, s, baseline);
}

SearchSpace01::SearchSpace01(const std::vector<ChannelSearch>& channels) {
  for (std::size_t c = 0; c < channels.size(); ++c) {
    baseline_.push_back(channels[c].baseline);
    AddChannel(channels.size() > 1 ? channels[c].name + "." : "", static_cast<int>(c),
               channels[c].search, channels[c].baseline);
  }
}

void SearchSpace01::AddChannel(const std::string& prefix, int channel, const SearchSpace& s,
                               const Gains& baseline) {
  auto add = [&](const std::string& name, int index, const std::optional<Box>& box) {
    if (!box) return;
    SearchParameter p;
    p.name = prefix + name;
    p.channel = channel;
    p.index = index;
    p.lo = box->lo;
    p.hi = box->hi;
    p.log = p.lo > 0.0 && p.hi / p.lo >= kLogSpanRatio;
    if (p.hi > p.lo) params_.push_back(p);  // a point box is a fixed gain
  };
  const std::optional<Box>* scalar[] = {&s.delta1, &s.delta2, &s.K, &s.L};  // kScalarGains' order
  for (int i = 0; i < kGammaIndex; ++i) add(GainName(i), i, *scalar[i]);
  for (std::size_t j = 0; j < s.Gamma.size() && static_cast<int>(j) <= baseline.Order(); ++j)
    add(GainName(kGammaIndex + static_cast<int>(j)), kGammaIndex + static_cast<int>(j), s.Gamma[j]);
}

double SearchSpace01::Get(const Gains& g, int index) { return GainAt(g, index); }

void SearchSpace01::Set(Gains& g, int index, double v) { GainAt(g, index) = v; }

Design SearchSpace01::ToDesign(const std::vector<double>& u) const {
  if (u.size() != params_.size()) throw std::invalid_argument("search point has wrong size");
  Design d = baseline_;
  for (std::size_t i = 0; i < params_.size(); ++i) {
    const SearchParameter& p = params_[i];
    const double t = std::clamp(u[i], 0.0, 1.0);
    const double x = p.log ? p.lo * std::pow(p.hi / p.lo, t) : p.lo + t * (p.hi - p.lo);
    Set(d[static_cast<std::size_t>(p.channel)], p.index, std::clamp(x, p.lo, p.hi));
  }
  return d;
}

std::vector<double> SearchSpace01::ToUnit(const Design& d) const {
  if (d.size() != baseline_.size()) throw std::invalid_argument("design has wrong channel count");
  std::vector<double> u(params_.size());
  for (std::size_t i = 0; i < params_.size(); ++i) {
    const SearchParameter& p = params_[i];
    const double x = std::clamp(Get(d[static_cast<std::size_t>(p.channel)], p.index), p.lo, p.hi);
    u[i] = p.log ? std::log(x / p.lo) / std::log(p.hi / p.lo) : (x - p.lo) / (p.hi - p.lo);
    u[i] = std::clamp(u[i], 0.0, 1.0);
  }
  return u;
}

bool SearchSpace01::Contains(const Design& d) const {
  if (d.size() != baseline_.size()) return false;
  for (const SearchParameter& p : params_) {
    const double x = Get(d[static_cast<std::size_t>(p.channel)], p.index);
    if (!(x >= p.lo && x <= p.hi)) return false;
  }
  return true;
}

}  // namespace dobtc
