#pragma once
// Counts heap allocations of the threads that ask for it, through the replaced global
// operator new of the test program. Include in exactly one source file of a test
// program: it defines the replaceable allocation functions.

#include <atomic>
#include <cstdlib>
#include <new>

namespace pneumarm::testing {

inline std::atomic<long> g_allocations{0};
inline thread_local bool g_count_allocations = false;

// the allocations this thread makes while `f` runs
template <typename F>
long AllocationsDuring(F&& f) {
  const long before = g_allocations.load();
  g_count_allocations = true;
  f();
  g_count_allocations = false;
  return g_allocations.load() - before;
}

}  // namespace pneumarm::testing

void* operator new(std::size_t size) {
  if (pneumarm::testing::g_count_allocations) ++pneumarm::testing::g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
