#include "calibration/solver_module_file.h"

#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string_view>
#include <vector>

#ifndef ISU_BUILD_ID
#error "ISU_BUILD_ID is set by the top CMakeLists.txt"
#endif

namespace isu {
namespace {

constexpr std::size_t kMaxModuleBytes = std::size_t(1) << 30;

std::string kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a folder";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

#if defined(__x86_64__)
constexpr unsigned kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr unsigned kMachine = EM_AARCH64;
#else
constexpr unsigned kMachine = 0;  // not checked
#endif

// Whether [offset, offset + size) lies in a file of `file_size` bytes (no overflow).
bool inside(std::uint64_t offset, std::uint64_t size, std::size_t file_size) {
  return offset <= file_size && size <= file_size - offset;
}

std::string check_elf(const std::vector<char>& bytes) {
  const std::size_t n = bytes.size();
  if (n < sizeof(Elf64_Ehdr) || std::memcmp(bytes.data(), ELFMAG, SELFMAG) != 0) return "not an ELF shared object";
  Elf64_Ehdr eh;
  std::memcpy(&eh, bytes.data(), sizeof eh);
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_type != ET_DYN) return "not a 64-bit ELF shared object";
  if (kMachine != 0 && eh.e_machine != kMachine) return "an ELF shared object for another processor";
  if (eh.e_phentsize != sizeof(Elf64_Phdr) || !inside(eh.e_phoff, std::uint64_t(eh.e_phnum) * sizeof(Elf64_Phdr), n))
    return "truncated or damaged: its program headers lie beyond its " + std::to_string(n) + " bytes";
  for (unsigned i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph;
    std::memcpy(&ph, bytes.data() + eh.e_phoff + i * sizeof ph, sizeof ph);
    if (!inside(ph.p_offset, ph.p_filesz, n))
      return "truncated: segment " + std::to_string(i) + " ends at byte " + std::to_string(ph.p_offset + ph.p_filesz) +
             " of a " + std::to_string(n) + "-byte file";
  }
  if (eh.e_shnum != 0) {
    if (eh.e_shentsize != sizeof(Elf64_Shdr) || !inside(eh.e_shoff, std::uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr), n))
      return "truncated: its section headers lie beyond its " + std::to_string(n) + " bytes";
    for (unsigned i = 0; i < eh.e_shnum; ++i) {
      Elf64_Shdr sh;
      std::memcpy(&sh, bytes.data() + eh.e_shoff + i * sizeof sh, sizeof sh);
      if (sh.sh_type != SHT_NOBITS && !inside(sh.sh_offset, sh.sh_size, n))
        return "truncated: section " + std::to_string(i) + " ends beyond its " + std::to_string(n) + " bytes";
    }
  }
  return "";
}

}  // namespace

std::string solver_module_build_marker() { return std::string("isu-solver-build-id:") + ISU_BUILD_ID; }

std::string check_solver_module_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno == ENOENT ? "no such file" : std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return kind_of(st.st_mode) + ", not a regular file";
  if (std::size_t(st.st_size) > kMaxModuleBytes) return "larger than 1 GiB: not a solver module";
  // O_NONBLOCK: should the path be swapped for a FIFO after the stat, the open does not block.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return "not a regular file";
  std::vector<char> bytes(std::size_t(st.st_size));
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t r = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return std::strerror(errno);
    if (r == 0) break;
    got += std::size_t(r);
  }
  bytes.resize(got);
  if (std::string why = check_elf(bytes); !why.empty()) return why;
  const std::string marker = solver_module_build_marker();
  if (std::string_view(bytes.data(), bytes.size()).find(marker) == std::string_view::npos)
    return "not this build's solver module (no build id " + std::string(ISU_BUILD_ID) + ": another build or version of isu)";
  return "";
}

}  // namespace isu
