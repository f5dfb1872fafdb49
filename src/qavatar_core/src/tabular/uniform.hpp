#pragma once

// Private to the tabular sources: a uniform draw in [0, 1) from the raw 64-bit generator, so
// that seeded results do not depend on the standard library's distributions.
#include <random>

namespace qavatar_core::tabular::detail {

inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace qavatar_core::tabular::detail
