#pragma once
// Order statistics for benchmarks, experiment tables and batch summaries: one definition of the median
// and the percentiles everywhere.
//
// Quantiles interpolate linearly between order statistics (Hyndman and Fan's type 7, the default of
// NumPy's percentile and R's quantile): for sorted x_0 <= ... <= x_{n-1}, h = q (n - 1) and
//   Q(q) = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)).
// So the median of an even count is the mean of the two middle values, and p90 of 10 values is
// x_8 + 0.1 (x_9 - x_8), not the nearest-rank x_8 (or x_9).

#include <vector>

namespace vsrrt {

/// The q-quantile of `values` (see the file comment), q in [0, 1].
/// @throws vsrrt::Error when `values` is empty or holds a NaN, or q is outside [0, 1].
double Quantile(std::vector<double> values, double q);

/// Quantile(values, 0.5). @throws vsrrt::Error as Quantile.
double Median(std::vector<double> values);

/// The finite entries of `values` (NaN and +-inf dropped), in their order.
std::vector<double> FiniteValues(std::vector<double> values);

/// The median of the finite entries of `values`; NaN when there is none (a table cell "-").
double FiniteMedian(std::vector<double> values);

}  // namespace vsrrt
