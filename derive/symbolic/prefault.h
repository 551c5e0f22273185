// Mapping in memory that is about to be written in full (internal to
// derive/symbolic).
#pragma once

#include <cstddef>

namespace bipedgen::symbolic::detail {

// Maps in the whole pages of [p, p + bytes) for writing, in one system call
// (madvise(MADV_POPULATE_WRITE), Linux 5.14 and later), keeping what they
// hold. For fresh memory the caller writes in full right away (an emitted
// text, a node arena chunk, a hash table): its pages would otherwise fault one
// by one on their first write, a trap each. On the 2-core virtual machine
// docs/benchmarks.md measures on, a fault costs about 8.5 us a page; mapped by
// the call, 0.7 us, and 4.3 us more at the first write (the hypervisor's own
// mapping): about 40% less. Pages already mapped cost a look-up. The partial pages at either end are left to
// fault (they may belong to other blocks). Elsewhere, or if the call fails,
// nothing happens: the pages fault as they are written.
void PrefaultPages(void* p, std::size_t bytes) noexcept;

}  // namespace bipedgen::symbolic::detail
