// Counts heap allocations in a test binary, for the tests that show a path allocates nothing
// (DESIGN.md: no heap on the control thread). allocation_counter.cpp replaces every form of the
// global operator new and new[] (plain, nothrow, align_val_t, both) with malloc/aligned_alloc
// plus a relaxed atomic count, and the matching deletes with free. Link the target
// hesa::test_allocation_counter and call allocation_count() (or use AllocationCounter): that
// reference pulls the one object file with the replacement out of the archive; a binary that
// links the target but never calls the API keeps the standard operators.
//
// The count is process-wide, every thread: what the region under test calls, and whatever any
// other thread of the test allocates meanwhile, is in the difference.
#pragma once

#include <cstdint>
#include <new>

namespace hesa::test {

/// Heap allocations (every operator new / new[] form) since the process started.
std::uint64_t allocation_count() noexcept;

/// The allocations made since construction: `AllocationCounter c; run(); EXPECT_EQ(c.count(), 0u);`
class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(allocation_count()) {}
  std::uint64_t count() const noexcept { return allocation_count() - start_; }
  void restart() noexcept { start_ = allocation_count(); }

 private:
  std::uint64_t start_;
};

/// The self-check that the counter is live in the caller's binary: one ::operator new/delete
/// pair made here, in the caller's translation unit (an explicit call, which the compiler never
/// elides, unlike a new-expression), and the number of allocations the counter saw for it.
/// Exactly 1 when the replacement is linked and counting: `ASSERT_EQ(count_probe_allocation(), 1u)`.
inline std::uint64_t count_probe_allocation() {
  const AllocationCounter counter;
  ::operator delete(::operator new(8));
  return counter.count();
}

}  // namespace hesa::test
