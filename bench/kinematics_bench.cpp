// Placeholder until the kinematics module lands.
#include <benchmark/benchmark.h>
