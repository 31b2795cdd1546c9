// Helpers shared by the unit tests: deterministic random directions and layout sets.
#pragma once

#include <envmap/core/layout.h>

#include <random>
#include <string>
#include <vector>

namespace envmap::test {

// Uniform random unit vectors (Marsaglia's method), deterministic for a seed.
std::vector<Vec3> randomDirections(size_t n, unsigned seed);

// A spec for every layout and cube arrangement and convention, at size n.
std::vector<LayoutSpec> everyLayoutSpec(int n);

std::string sharedPath(const std::string& rel);  // "" when ../shared is absent
bool haveShared();

}  // namespace envmap::test
