// simulate --trajectory's CSV (trajectory_csv.hpp).

#include "trajectory_csv.hpp"

#include <cstdio>

#include "dobtc/vehicle.hpp"

namespace dobtc::api_internal {

/// SPEC 9's columns, and with sensors (SPEC 11) the measured ya, yb.
std::string ChannelTrajectoryCsv(const std::vector<TrajectoryPoint>& traj, bool sensors) {
  std::string out = sensors ? "t,r,xa,xb,U,d,dhat,zeta,ya,yb\n" : "t,r,xa,xb,U,d,dhat,zeta\n";
  char line[512];
  for (const auto& p : traj) {
    std::snprintf(line, sizeof line, "%.10g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", p.t,
                  p.r, p.xa, p.xb, p.U, p.d, p.dhat, p.zeta);
    out += line;
    if (sensors) {
      std::snprintf(line, sizeof line, ",%.17g,%.17g", p.ya, p.yb);
      out += line;
    }
    out += "\n";
  }
  return out;
}

/// Every state and command; with sensors (SPEC 11) also each channel's measured ya, yb.
std::string VehicleTrajectoryCsv(const std::vector<VehicleTrajectoryPoint>& traj, bool sensors) {
  std::string out =
      "t,roll,roll_rate,pitch,pitch_rate,yaw,yaw_rate,h,h_rate,U_phi,U_theta,U_psi,U_h,"
      "omega1,omega2,omega3,omega4,omega_cmd1,omega_cmd2,omega_cmd3,omega_cmd4";
  for (int c = 0; c < kVehicleChannels; ++c) {
    const std::string n = VehicleChannelName(c);
    out += ",r_" + n + ",d_" + n + ",dhat_" + n + ",zeta_" + n;
  }
  out += ",saturated";
  if (sensors)
    for (int c = 0; c < kVehicleChannels; ++c)
      out += ",ya_" + VehicleChannelName(c) + ",yb_" + VehicleChannelName(c);
  out += "\n";
  char buf[64];
  for (const VehicleTrajectoryPoint& p : traj) {
    std::snprintf(buf, sizeof buf, "%.10g", p.t);
    out += buf;
    auto put = [&](double v) {
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      out += buf;
    };
    for (double x : p.x) put(x);
    for (double u : p.U) put(u);
    for (double w : p.omega) put(w);
    for (double w : p.omega_cmd) put(w);
    for (int c = 0; c < kVehicleChannels; ++c) {
      put(p.r[c]);
      put(p.d[c]);
      put(p.dhat[c]);
      put(p.zeta[c]);
    }
    out += p.saturated ? ",1" : ",0";
    if (sensors)
      for (int c = 0; c < kVehicleChannels; ++c) {
        put(p.ya[static_cast<std::size_t>(c)]);
        put(p.yb[static_cast<std::size_t>(c)]);
      }
    out += "\n";
  }
  return out;
}

}  // namespace dobtc::api_internal
