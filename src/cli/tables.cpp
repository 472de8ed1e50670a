#include "tables.hpp"

#include <cstdio>

#include "dobtc/json_io.hpp"

namespace dobtc::cli {

std::string MetricsTable(const Problem& problem, const std::vector<Metrics>& metrics) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s: %s channel, %s, %s quadrature, h = %g s, T = %g s\n",
                problem.name.c_str(), std::string(ToString(problem.channel)).c_str(),
                std::string(ToString(problem.sim.switch_function)).c_str(),
                std::string(ToString(problem.sim.quadrature)).c_str(), problem.sim.h,
                problem.sim.T);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-4s %-10s %11s %11s %11s %11s %11s %11s %11s %11s\n", "#",
                "family", "ISE", "IAE", "ITAE", "est_rms", "effort", "u_max", "tv_per_s",
                "ss_err");
  out += buf;
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const Metrics& m = metrics[i];
    const std::string fam(ToString(problem.scenarios[i].family));
    if (m.diverged) {
      std::snprintf(buf, sizeof buf, "%-4zu %-10s DIVERGED at t = %.4f s\n", i, fam.c_str(),
                    m.diverged_at);
    } else {
      std::snprintf(buf, sizeof buf,
                    "%-4zu %-10s %11.4e %11.4e %11.4e %11.4e %11.4e %11.4e %11.4e %11.4e\n", i,
                    fam.c_str(), m.ISE, m.IAE, m.ITAE, m.est_rms, m.effort, m.u_max, m.tv_per_s,
                    m.ss_err);
    }
    out += buf;
  }
  return out;
}

}  // namespace dobtc::cli
