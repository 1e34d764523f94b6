// Transparent huge pages for the heap of the commands that learn.
#pragma once

namespace alm::app {

/// For `alm run`, `alm sweep` and `alm view`: where the kernel gives transparent huge pages only
/// to memory that asks for them (the "madvise" mode, Debian's default) and glibc can ask
/// (glibc.malloc.hugetlb, glibc 2.35 on), starts this program once more, the same arguments,
/// with GLIBC_TUNABLES asking for them. Does nothing if GLIBC_TUNABLES already says
/// glibc.malloc.hugetlb (=0 turns this off), under a sanitizer or Valgrind, or if the
/// restart cannot be made (the command then runs as it is). Results are the same either way.
void prefer_huge_pages(int argc, char** argv);

}  // namespace alm::app
