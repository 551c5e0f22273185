#include "tests/support/counting_allocator.h"

#include <atomic>
#include <cstdlib>
#include <new>

// GCC cannot see that the replaced new and delete pair up.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace bipedgen::test_support {

long AllocationCount() noexcept { return g_allocations.load(std::memory_order_relaxed); }

}  // namespace bipedgen::test_support
