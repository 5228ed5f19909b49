// Which arches this test run covers. The per-arch tests are registered with ctest only for the
// arches that configure found this CPU to run (the others are built, not run). This program
// asks the CPU itself and fails where the two disagree: an arch this CPU runs whose tests are
// not registered (they would be left out silently), or one registered that it cannot run (its
// tests would skip themselves). It prints the line that `make test` shows at the end.
// TRISTEREO_ARCH_COVERAGE: "<arch>=run" or "<arch>=skip" for each arch the tests are built for.
#include <cstdio>
#include <sstream>
#include <string>

namespace {

bool cpu_runs(const std::string& arch) {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (arch == "sse2") return __builtin_cpu_supports("sse2");
  if (arch == "sse4_2") return __builtin_cpu_supports("sse4.2");
  if (arch == "avx2")
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
           __builtin_cpu_supports("bmi2");
  if (arch == "avx512bw")
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
           __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
  if (arch == "avx512_icelake")
    return __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512vpopcntdq") && __builtin_cpu_supports("avx512bitalg") &&
           __builtin_cpu_supports("avx512vbmi");
  return false;
#elif defined(__aarch64__)
  return arch == "neon64";
#else
  return false;
#endif
}

}  // namespace

int main() {
  std::istringstream list(TRISTEREO_ARCH_COVERAGE);
  std::string entry, run, skipped, wrong;
  while (list >> entry) {
    const auto eq = entry.find('=');
    const std::string arch = entry.substr(0, eq);
    const bool registered = entry.substr(eq + 1) == "run", runs = cpu_runs(arch);
    (registered ? run : skipped) += " " + arch;
    if (registered != runs)
      wrong += " " + arch +
               (runs ? " (this CPU runs it; its tests are not registered)"
                     : " (registered; this CPU cannot run it)");
  }
  std::printf("per-arch tests run for:%s; skipped, as this CPU cannot run them:%s\n",
              run.empty() ? " none" : run.c_str(), skipped.empty() ? " none" : skipped.c_str());
  if (!wrong.empty()) {
    std::printf("arch_coverage: configure and this CPU disagree:%s\n", wrong.c_str());
    return 1;
  }
  return 0;
}
