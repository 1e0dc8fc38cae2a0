#include "vsrrt/common/seed_list.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <set>
#include <sstream>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// A non-negative decimal integer, the whole of `text`.
std::uint64_t ParseSeed(const std::string& text, const std::string& list, const std::string& item) {
  const std::string t = Trim(text);
  if (t.empty() || !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
    Throw("seed list '{}': '{}' is not a non-negative integer or a range A-B", list, item);
  errno = 0;
  const unsigned long long value = std::strtoull(t.c_str(), nullptr, 10);
  if (errno == ERANGE) Throw("seed list '{}': '{}' is too large for a seed", list, item);
  return static_cast<std::uint64_t>(value);
}

}  // namespace

std::vector<std::uint64_t> ParseSeedList(const std::string& text, std::size_t max_seeds) {
  if (Trim(text).empty()) Throw("seed list is empty: give seeds like '0-99' or '0,3,7-9'");
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  std::stringstream ss(text);
  std::string raw;
  // getline drops a trailing empty item; catch "0,1," explicitly.
  if (Trim(text).back() == ',') Throw("seed list '{}': empty item after the last ','", text);
  while (std::getline(ss, raw, ',')) {
    const std::string item = Trim(raw);
    if (item.empty()) Throw("seed list '{}': empty item between commas", text);
    std::uint64_t first, last;
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      first = last = ParseSeed(item, text, item);
    } else {
      if (dash == 0) Throw("seed list '{}': '{}' is not a non-negative integer or a range A-B", text, item);
      first = ParseSeed(item.substr(0, dash), text, item);
      last = ParseSeed(item.substr(dash + 1), text, item);
      if (last < first) Throw("seed list '{}': range '{}' ends below its start", text, item);
    }
    if (last - first >= max_seeds || seeds.size() + (last - first + 1) > max_seeds)
      Throw("seed list '{}' has more than {} seeds", text, max_seeds);
    for (std::uint64_t s = first;; ++s) {
      if (!seen.insert(s).second) Throw("seed list '{}': seed {} is given twice", text, s);
      seeds.push_back(s);
      if (s == last) break;
    }
  }
  return seeds;
}

}  // namespace vsrrt
