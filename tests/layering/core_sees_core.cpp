// Compiles with the core layer's include path: core headers see each other.
#include "dobtc/batch.hpp"
#include "dobtc/stability.hpp"
#include "dobtc/vehicle_stability.hpp"  // the vehicle drivers are core (issue 20)
int main() { return 0; }
