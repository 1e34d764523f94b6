#include "huge_pages.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include <unistd.h>

#if defined(__GLIBC__)
#include <gnu/libc-version.h>
#endif

// Why: a learning run's memory is mostly fresh, written once (LWPR's fields, MuJoCo's arenas,
// the records), and on a virtual machine each first touch of a 4 KB page is a costly fault: the
// 7-DOF figure-eight took 8,600 of them, 13 % of its time; with 2 MB pages 1,500. glibc reads
// its tunables once, before main, so the only way to ask for them is to start again.

namespace alm::app {

namespace {

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

bool glibc_can_ask() {
#if defined(__GLIBC__)
  int major = 0, minor = 0;
  return std::sscanf(gnu_get_libc_version(), "%d.%d", &major, &minor) == 2 && (major > 2 || (major == 2 && minor >= 35));
#else
  return false;
#endif
}

bool kernel_gives_when_asked() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(in, modes);
  return modes.find("[madvise]") != std::string::npos;  // [always]: no need; [never]: no use
}

}  // namespace

void prefer_huge_pages(int argc, char** argv) {
  if (argc < 2 || !argv[1]) return;
  const std::string command = argv[1];
  if (command != "run" && command != "sweep" && command != "view") return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;  // said already (or done)
  const char* preload = std::getenv("LD_PRELOAD");
  if (sanitized() || (preload && std::strstr(preload, "vgpreload"))) return;
  if (!glibc_can_ask() || !kernel_gives_when_asked()) return;
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return;
  self[n] = '\0';
  const std::string value = tunables && *tunables ? std::string(tunables) + ":glibc.malloc.hugetlb=1" : "glibc.malloc.hugetlb=1";
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv(self, argv);
  // not restarted: go on as we are, the tunable still set so that no child tries again
}

}  // namespace alm::app
