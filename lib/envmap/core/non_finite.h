// Non-finite texels (NaN, +-Inf): HDR captures and renders carry a few, and one of them
// spreads through every filter footprint that touches it. Policies, chosen per task.
#pragma once

#include <envmap/core/image.h>

#include <optional>
#include <string>
#include <vector>

namespace envmap {

enum class NanPolicy { Keep, Zero, Neighbors };
const char* nanPolicyName(NanPolicy p);  // keep zero neighbors
std::optional<NanPolicy> parseNanPolicy(const std::string& name);
std::vector<std::string> nanPolicyNames();

// Replaces non-finite values per policy (Neighbors: the mean of the finite values of the
// same channel in the 3x3 neighbourhood, read before any replacement; 0 if none); returns
// how many texels had any.
size_t handleNonFinite(Image& img, NanPolicy policy);

}  // namespace envmap
