// What one page fault costs on this machine: touch 2000 fresh anonymous pages and time it.
// docs/performance.md uses it for the floor of a whole process (a fault costs 12-18 us in the
// development machine's virtual machine, so a process's few hundred faults are milliseconds).
// Run: build/bench/page_fault_cost
#include <sys/mman.h>

#include <chrono>
#include <cstdio>

int main() {
  constexpr std::size_t kPages = 2000, kPage = 4096;
  void* map = mmap(nullptr, kPages * kPage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED) return 1;
  volatile char* p = static_cast<char*>(map);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < kPages; ++i) p[i * kPage] = 1;
  const std::chrono::duration<double, std::micro> took = std::chrono::steady_clock::now() - start;
  std::printf("%.2f us per page fault (%zu fresh pages)\n", took.count() / double(kPages), kPages);
  munmap(map, kPages * kPage);
  return 0;
}
