#pragma once
// Replaces the global operator new of a test executable (include it in one
// file only) to count every allocation made while countAllocationHere()
// says so; the including test defines countAllocationHere().
#include <atomic>
#include <cstdlib>
#include <new>

bool countAllocationHere();
inline std::atomic<long> g_counted_allocations{0};

// These replacements pair operator new with malloc and delete with free on
// purpose; GCC cannot see that and warns at every call site.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  if (countAllocationHere()) ++g_counted_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
