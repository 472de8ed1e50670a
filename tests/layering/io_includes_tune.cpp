// Must NOT compile with the io layer's include path: io may not use the tuner.
#include "dobtc/objective.hpp"
int main() { return 0; }
