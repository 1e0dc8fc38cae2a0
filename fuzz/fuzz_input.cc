#include "fuzz/fuzz_input.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace vsrrt::fuzz {
namespace {

std::vector<std::string>& ScratchFiles() {
  static std::vector<std::string> files;
  return files;
}

// At exit, the scratch files go (after a crash they stay, beside the input libFuzzer saved).
void RemoveScratchFiles() {
  std::error_code ignored;
  for (const std::string& f : ScratchFiles()) std::filesystem::remove(f, ignored);
}

std::string ScratchFolder() {
  if (const char* env = std::getenv("VSRRT_FUZZ_SCRATCH"); env && *env) return env;
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
  return std::filesystem::temp_directory_path().string();
}

}  // namespace

std::string WriteScratchFile(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static const std::string folder = ScratchFolder();
  const std::string path = folder + "/vsrrt_fuzz_" + std::to_string(::getpid()) + "_" + name;
  if (std::find(ScratchFiles().begin(), ScratchFiles().end(), path) == ScratchFiles().end()) {
    if (ScratchFiles().empty()) std::atexit(RemoveScratchFiles);
    ScratchFiles().push_back(path);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out.flush()) throw std::runtime_error("cannot write the fuzz scratch file " + path);
  return path;
}

void Finding(const char* harness, const std::string& what) {
  std::fprintf(stderr, "fuzz_%s: FINDING: %s\n", harness, what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace vsrrt::fuzz
