#pragma once
// Seed lists as the command line gives them ("0-99", "0,3,7-9"): for `vsrrt batch` and the experiment
// drivers in bench/.

#include <cstdint>
#include <string>
#include <vector>

namespace vsrrt {

/// Parses a seed list: comma-separated seeds and inclusive ranges, e.g. "0-99" or "0,3,7-9" (spaces
/// around items are allowed). Seeds keep the order given.
/// @throws vsrrt::Error naming the list and the offending item: empty list or item, not a non-negative
///   integer, a range whose end is below its start, a seed given twice, more than `max_seeds` seeds.
std::vector<std::uint64_t> ParseSeedList(const std::string& text, std::size_t max_seeds = 100000);

}  // namespace vsrrt
