#pragma once

#include <algorithm>
#include <vector>

namespace sonar::core {

/// The q-quantile (q in [0, 1]) of values by linear interpolation between order statistics
/// (q = 0.5 of an even count is the mean of the two middle values); 0 for no values.
inline double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double frac = pos - static_cast<double>(i);
  return i + 1 < values.size() ? values[i] + frac * (values[i + 1] - values[i]) : values[i];
}

}  // namespace sonar::core
