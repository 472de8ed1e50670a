// Must NOT compile with the core layer's include path: core may not use the problem files.
#include "dobtc/problem.hpp"
int main() { return 0; }
