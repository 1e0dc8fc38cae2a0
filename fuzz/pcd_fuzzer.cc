// Fuzz harness: PCD files through LoadPcd (vsrrt/perception/pcd_io.h), as `vsrrt segment --cloud` reads them.
// Beyond the taxonomy, a cloud that loads must be consistent: labels and colours per point, and an
// organized cloud's width x height its point count.
#include "fuzz/fuzz_input.h"
#include "vsrrt/perception/pcd_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "input.pcd");
  vsrrt::fuzz::ExpectBadInputOnly("pcd", path, [&] {
    const vsrrt::PointCloud cloud = vsrrt::LoadPcd(path);
    if (!cloud.rgb.empty() && cloud.rgb.size() != cloud.size()) vsrrt::fuzz::Finding("pcd", "rgb size != points");
    if (!cloud.labels.empty() && cloud.labels.size() != cloud.size())
      vsrrt::fuzz::Finding("pcd", "labels size != points");
    if (!cloud.empty() && std::size_t(cloud.width) * std::size_t(cloud.height) != cloud.size())
      vsrrt::fuzz::Finding("pcd", "width x height != points");
  });
  return 0;
}
