#include "vsrrt/common/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vsrrt/common/error.h"

namespace vsrrt {

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) Throw("Quantile of an empty set");
  if (!(q >= 0 && q <= 1)) Throw("Quantile: q = {} is outside [0, 1]", q);
  if (std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); }))
    Throw("Quantile: the {} values include NaN", values.size());
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(position));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(lo);
  // At an order statistic itself, that value (no 0 * inf when the next one is infinite).
  return fraction == 0 ? values[lo] : values[lo] + fraction * (values[hi] - values[lo]);
}

double Median(std::vector<double> values) { return Quantile(std::move(values), 0.5); }

std::vector<double> FiniteValues(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  return values;
}

double FiniteMedian(std::vector<double> values) {
  values = FiniteValues(std::move(values));
  return values.empty() ? std::numeric_limits<double>::quiet_NaN() : Median(std::move(values));
}

}  // namespace vsrrt
