// Runs a fuzz harness (its LLVMFuzzerTestOneInput) over files and folders of inputs without
// libFuzzer: the seed corpus and every regression input, in the ordinary test builds (g++,
// the sanitizer build, aarch64 under qemu). A harness check that fails aborts, and so fails the
// test. Usage: fuzz_replay_<harness> PATH... (a missing folder is skipped; at least one input
// must be replayed).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <dirent.h>
#include <sys/stat.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

bool read_all(const std::string& path, std::vector<std::uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  bytes.clear();
  std::uint8_t buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
    bytes.insert(bytes.end(), buffer, buffer + n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string path = argv[i];
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) {
      std::printf("(no %s)\n", path.c_str());
      continue;
    }
    if (!S_ISDIR(st.st_mode)) {
      files.push_back(path);
      continue;
    }
    std::vector<std::string> in_folder;
    if (DIR* d = ::opendir(path.c_str())) {
      while (dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name[0] != '.') in_folder.push_back(path + "/" + name);
      }
      ::closedir(d);
    }
    std::sort(in_folder.begin(), in_folder.end());
    files.insert(files.end(), in_folder.begin(), in_folder.end());
  }
  std::vector<std::uint8_t> bytes;
  for (const auto& f : files) {
    if (!read_all(f, bytes)) {
      std::printf("cannot read %s\n", f.c_str());
      return 1;
    }
    std::printf("%s (%zu bytes)\n", f.c_str(), bytes.size());
    std::fflush(stdout);
    // a copy of exactly the input's size, so that a read past it is caught
    std::vector<std::uint8_t> exact(bytes.begin(), bytes.end());
    LLVMFuzzerTestOneInput(exact.empty() ? nullptr : exact.data(), exact.size());
  }
  std::printf("replayed %zu inputs\n", files.size());
  return files.empty() ? 1 : 0;
}
