// Must NOT compile with the tune layer's include path: tune may not use the report.
#include "dobtc/report.hpp"
int main() { return 0; }
