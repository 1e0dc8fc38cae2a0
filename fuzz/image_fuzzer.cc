// Fuzz harness: image files through ReadImage and ReadPng16 (vsrrt/common/image.h), as `vsrrt match
// --img1/--img2` and a servo reference's images are read. An image that loads has the size its pixels fill.
#include "fuzz/fuzz_input.h"
#include "vsrrt/common/image.h"

namespace {

template <typename T>
void CheckShape(const vsrrt::Image<T>& image, int channels) {
  if (image.width < 1 || image.height < 1 || image.channels != channels ||
      image.data.size() != std::size_t(image.width) * image.height * channels)
    vsrrt::fuzz::Finding("image", "an image loaded with an inconsistent shape");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "image.png");
  vsrrt::fuzz::ExpectBadInputOnly("image", path, [&] { CheckShape(vsrrt::ReadImage(path), 3); });
  vsrrt::fuzz::ExpectBadInputOnly("image", path, [&] { CheckShape(vsrrt::ReadImage(path, /*grey=*/true), 1); });
  vsrrt::fuzz::ExpectBadInputOnly("image", path, [&] { CheckShape(vsrrt::ReadPng16(path), 1); });
  return 0;
}
