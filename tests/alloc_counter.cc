#include "alloc_counter.h"

#include <cstdlib>
#include <new>

namespace {
std::atomic<int> g_active{0};
std::atomic<long> g_count{0};

void* Allocate(std::size_t n) {
  if (g_active.load(std::memory_order_relaxed) > 0) g_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return Allocate(n); }
void* operator new[](std::size_t n) { return Allocate(n); }
// The nothrow forms too (std::stable_sort's temporary buffer), so that every new this file's
// deletes free came from malloc (ASan checks the pairing).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return Allocate(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace wbmppi::testing {

AllocationCounter::AllocationCounter() {
  g_count.store(0);
  g_active.fetch_add(1);
}
AllocationCounter::~AllocationCounter() { g_active.fetch_sub(1); }
long AllocationCounter::count() const { return g_count.load(); }

}  // namespace wbmppi::testing
