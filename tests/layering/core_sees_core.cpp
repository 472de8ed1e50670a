// Compiles with the core layer's include path: core headers see each other.
#include "dobtc/batch.hpp"
#include "dobtc/stability.hpp"
int main() { return 0; }
