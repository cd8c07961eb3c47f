#pragma once
// The shape every criterion's residual takes: its value, its slope over the
// criterion's argument, and whether it acts at all (a solver skips the
// derivative work of one that does not). Templated for ceres::Jet.
#include "hrik/math/inline.h"

namespace hrik {

template <class T>
struct Penalty {
  T value = T(0.0);
  T slope = T(0.0);
  bool active = false;
};

// weight * (margin - x) / margin below the margin, 0 from the margin on.
template <class T>
HRIK_INLINE Penalty<T> belowMargin(const T& x, double margin, double weight) {
  if (!(x < margin)) return {};
  return {T(weight * (margin - x) / margin), T(-weight / margin), true};
}

}  // namespace hrik
