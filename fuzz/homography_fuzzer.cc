// Fuzz harness: homography text files through ReadHomography (vsrrt/servo/matcher.h), as
// `vsrrt match --homography FILE` reads them. A homography that loads is 9 finite numbers.
#include <cmath>

#include "fuzz/fuzz_input.h"
#include "vsrrt/servo/matcher.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "H.txt");
  vsrrt::fuzz::ExpectBadInputOnly("homography", path, [&] {
    const vsrrt::Homography H = vsrrt::ReadHomography(path);
    for (double h : H)
      if (!std::isfinite(h)) vsrrt::fuzz::Finding("homography", "a non-finite entry loaded");
  });
  return 0;
}
