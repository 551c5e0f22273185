// Link tests/support/counting_allocator.cc into a test binary and every
// global operator new in it is counted: a test reads the count before and
// after the code that must not allocate.
#pragma once

namespace bipedgen::test_support {

long AllocationCount() noexcept;

}  // namespace bipedgen::test_support
