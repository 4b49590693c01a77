// Heap-use counter for the no-alloc test programs. alloc_counter.cpp (linked into each
// no-alloc executable through the OBJECT library ztrack_alloc_counter) replaces the global
// operator new/new[] (plain, nothrow and over-aligned) and, on glibc, malloc/calloc/realloc; each call
// made while counting is on adds one. Not for CppUTest executables: CppUTest's leak
// detector replaces operator new too.
#pragma once

namespace ztrack_test {

/// Zeroes the count and starts counting allocations.
void alloc_counting_start();

/// Stops counting; returns the allocations seen since alloc_counting_start().
long alloc_counting_stop();

/// Allocations counted so far (counting on or off).
long alloc_count();

/// Checks that the counter sees operator new (plain and over-aligned) and (glibc) malloc; prints a FAIL line and
/// returns false if it does not, so that a pass of the caller's loop means something.
bool alloc_counter_self_test();

}  // namespace ztrack_test
