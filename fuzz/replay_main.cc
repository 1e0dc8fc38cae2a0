// The replay of a fuzz harness without libFuzzer: runs LLVMFuzzerTestOneInput once on every file given
// (folders: every file under them, in name order). Built with the project's compiler, so `make test`
// replays each harness's corpus and every crash found, with no clang. A finding aborts (the test fails).
// Usage: fuzz_NAME_replay PATH... ; "--optional PATH" skips PATH when it does not exist.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

// The files of `path`: itself, or every regular file under it, sorted.
std::vector<fs::path> InputsOf(const fs::path& path) {
  if (!fs::is_directory(path)) return {path};
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(path))
    if (entry.is_regular_file() && entry.path().filename() != "README.md") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t replayed = 0;
  for (int i = 1; i < argc; ++i) {
    const bool optional = std::string(argv[i]) == "--optional";
    if (optional && ++i == argc) break;
    const fs::path path = argv[i];
    if (!fs::exists(path)) {
      if (optional) {
        std::printf("skipped (absent): %s\n", path.c_str());
        continue;
      }
      std::fprintf(stderr, "%s: '%s' does not exist\n", argv[0], path.c_str());
      return 2;
    }
    for (const fs::path& file : InputsOf(path)) {
      std::ifstream in(file, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::printf("%s (%zu bytes)\n", file.c_str(), bytes.size());
      std::fflush(stdout);
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++replayed;
    }
  }
  if (replayed == 0) {
    std::fprintf(stderr, "%s: no inputs to replay\n", argv[0]);
    return 1;
  }
  std::printf("%zu inputs replayed, no finding\n", replayed);
  return 0;
}
