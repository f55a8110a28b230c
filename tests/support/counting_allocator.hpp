// A counting global allocator, to prove "allocation-free" in tests and benchmarks: an executable
// that links gnep_counting_allocator gets every form of global operator new/delete replaced, and
// the allocations of every thread are counted while armed. Under sanitizers (GNEP_SANITIZED) the
// sanitizer's allocator stays in charge: available() is false and the count stays 0.
#pragma once

namespace gnep_testing {

bool counting_available() noexcept;
void arm_allocation_counter() noexcept;      // resets the count, then counts
long disarm_allocation_counter() noexcept;   // stops counting, returns the count since arming
long allocation_count() noexcept;            // since arming

// Counts while alive.
struct AllocationScope {
  AllocationScope() noexcept { arm_allocation_counter(); }
  ~AllocationScope() { disarm_allocation_counter(); }
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  long count() const noexcept { return allocation_count(); }
};

}  // namespace gnep_testing
