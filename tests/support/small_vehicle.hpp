#pragma once
// A small vehicle problem (SPEC 10) for the tests that tune or trade it: cheap to simulate,
// with two channels searched, two scenarios and two plant draws.

#include <string>

namespace dobtc::testing {

/// A short vehicle (0.04 s at h = 2e-4: 200 samples) with roll and altitude searched, two
/// scenarios and two plants.
inline std::string SmallVehicle(const std::string& extra = "") {
  std::string s = R"(name = "tiny"
[simulation]
h = 0.0002
T = 0.04
switch = "sat"
phi = 0.05
)";
  for (const char* c : {"roll", "pitch", "yaw", "altitude"}) {
    s += std::string("[vehicle.") + c + "]\nreference = " +
         (std::string(c) == "altitude" ? "-0.5" : "0.05") + "\n[vehicle." + c +
         ".gains]\ndelta1 = 4.0\ndelta2 = 0.5\nK = 6.0\nL = 0.5\nGamma = [300.0, 5.0, 1.0]\n";
    if (std::string(c) == "roll" || std::string(c) == "altitude")
      s += std::string("[vehicle.") + c +
           ".search]\nK = [1.0, 50.0]\nL = [0.1, 2.0]\nGamma = [[50.0, 1000.0], [0.0, 10.0], "
           "[0.0, 5.0]]\n";
  }
  s += "[[scenario]]\n[[scenario]]\nroll = { family = \"constant\", d0 = 0.1 }\n";
  s += "[uncertainty]\nm = 0.1\ncount = 2\nseed = 4\n";
  return s + extra;
}

}  // namespace dobtc::testing
