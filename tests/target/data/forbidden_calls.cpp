// A translation unit that does what the target images must not: it allocates and computes in double. The
// symbol check must find both in its object file (tests/target: target.no_heap_symbols.detects_*).
#include <cstdlib>

void* allocates(std::size_t size) { return std::malloc(size); }

double computes_in_double(double a, double b) { return a * b + 1.0; }
