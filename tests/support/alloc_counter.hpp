// Counts heap allocations made by this thread while counting is on. alloc_counter.cpp replaces
// the global operator new of every test binary that calls these (the linker pulls it in).
#pragma once

#include <cstddef>

namespace hexapod::test {
void alloc_counting(bool on);
std::size_t allocations();
}  // namespace hexapod::test
