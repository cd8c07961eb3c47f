#pragma once
// How a solver's LM gets the slopes of its residuals.
#include <cstdint>

namespace hrik {

enum class Derivatives : std::uint8_t {
  kFiniteDifferences,   // one extra closed-form solve per slope
  kAutomatic,           // forward-mode ceres::Jet through the closed form
  kImplicit,            // the closed form's joint rates from the implicit function theorem
                        // (srs/arm_rates.h); whole-body solver only
};

inline const char* toString(Derivatives d) {
  switch (d) {
    case Derivatives::kFiniteDifferences: return "finite-differences";
    case Derivatives::kAutomatic: return "automatic";
    case Derivatives::kImplicit: return "implicit";
  }
  return "?";
}

}  // namespace hrik
