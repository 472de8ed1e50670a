#include "dobtc/metrics.hpp"

#include <stdexcept>

namespace dobtc {

const std::vector<std::string>& Metrics::Names() {
  static const std::vector<std::string> kNames{"ISE",    "IAE",   "ITAE",     "est_rms",
                                               "effort", "u_max", "tv_per_s", "ss_err"};
  return kNames;
}

double Metrics::Get(const std::string& name) const {
  if (name == "ISE") return ISE;
  if (name == "IAE") return IAE;
  if (name == "ITAE") return ITAE;
  if (name == "est_rms") return est_rms;
  if (name == "effort") return effort;
  if (name == "u_max") return u_max;
  if (name == "tv_per_s") return tv_per_s;
  if (name == "ss_err") return ss_err;
  if (name == "zeta_crossings") return zeta_crossings;
  if (name == "xa_max_abs") return xa_max_abs;
  throw std::invalid_argument("unknown metric '" + name + "'");
}

}  // namespace dobtc
