#include <bipedgen/derive/symbolic/traversal.h>

#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace bipedgen::symbolic::detail {

// Anonymous mappings are zero pages the kernel provides on first touch, so a
// large, sparsely used NodeMap costs only the pages its passes use; mremap
// grows one without copying.
void* ZeroedAllocate(std::size_t bytes) {
#if defined(__linux__)
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  return p;
#else
  void* p = std::calloc(bytes, 1);
  if (!p) throw std::bad_alloc();
  return p;
#endif
}

void* ZeroedGrow(void* p, std::size_t old_bytes, std::size_t new_bytes) {
#if defined(__linux__)
  void* q = mremap(p, old_bytes, new_bytes, MREMAP_MAYMOVE);
  if (q == MAP_FAILED) throw std::bad_alloc();
  return q;
#else
  void* q = std::realloc(p, new_bytes);
  if (!q) throw std::bad_alloc();
  std::memset(static_cast<char*>(q) + old_bytes, 0, new_bytes - old_bytes);
  return q;
#endif
}

void ZeroedFree(void* p, std::size_t bytes) {
  if (!p) return;
#if defined(__linux__)
  munmap(p, bytes);
#else
  (void)bytes;
  std::free(p);
#endif
}

}  // namespace bipedgen::symbolic::detail
