#pragma once
// Counts global operator new calls from every thread while a scope is active (Drake's LimitMalloc
// idea).

#include <atomic>

namespace wbmppi::testing {

/// Number of heap allocations made by any thread while at least one AllocationCounter is alive.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  long count() const;
};

}  // namespace wbmppi::testing
