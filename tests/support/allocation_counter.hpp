#pragma once
// Counts heap allocations, to prove that real-time code allocates nothing.
// One translation unit of a test executable writes
// MIDHMI_DEFINE_ALLOCATION_COUNTER at namespace scope; tests then wrap the
// code under test in an AllocationCounter scope.
//
// The counter interposes malloc and its relatives (glibc lets an executable
// replace them for every library it loads), so it sees operator new,
// Eigen's aligned_malloc and C code alike. Under AddressSanitizer, which
// owns malloc, nothing is counted and the counting tests skip
// (MIDHMI_FULL_ALLOCATION_COUNT is 0 there).
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define MIDHMI_FULL_ALLOCATION_COUNT 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MIDHMI_FULL_ALLOCATION_COUNT 0
#endif
#endif
#ifndef MIDHMI_FULL_ALLOCATION_COUNT
#define MIDHMI_FULL_ALLOCATION_COUNT 1
#endif

namespace midhmi::test {

inline std::atomic<long>& allocation_count() {
  static std::atomic<long> count{0};
  return count;
}
inline std::atomic<bool>& allocation_counting() {
  static std::atomic<bool> on{false};
  return on;
}
inline void note_allocation() {
  if (allocation_counting().load(std::memory_order_relaxed)) allocation_count().fetch_add(1, std::memory_order_relaxed);
}

/// Allocations made while this object lives.
class AllocationCounter {
 public:
  AllocationCounter() : start_(allocation_count().load()) { allocation_counting() = true; }
  ~AllocationCounter() { allocation_counting() = false; }
  long count() const { return allocation_count().load() - start_; }

 private:
  long start_;
};

}  // namespace midhmi::test

#if MIDHMI_FULL_ALLOCATION_COUNT
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}
#define MIDHMI_DEFINE_ALLOCATION_COUNTER                                                                   \
  extern "C" void* malloc(std::size_t n) {                                                                 \
    ::midhmi::test::note_allocation();                                                                     \
    return __libc_malloc(n);                                                                               \
  }                                                                                                        \
  extern "C" void* calloc(std::size_t n, std::size_t s) {                                                  \
    ::midhmi::test::note_allocation();                                                                     \
    return __libc_calloc(n, s);                                                                            \
  }                                                                                                        \
  extern "C" void* realloc(void* p, std::size_t n) {                                                       \
    ::midhmi::test::note_allocation();                                                                     \
    return __libc_realloc(p, n);                                                                           \
  }                                                                                                        \
  extern "C" void* aligned_alloc(std::size_t a, std::size_t n) {                                           \
    ::midhmi::test::note_allocation();                                                                     \
    return __libc_memalign(a, n);                                                                          \
  }                                                                                                        \
  extern "C" void* memalign(std::size_t a, std::size_t n) {                                                \
    ::midhmi::test::note_allocation();                                                                     \
    return __libc_memalign(a, n);                                                                          \
  }                                                                                                        \
  extern "C" int posix_memalign(void** p, std::size_t a, std::size_t n) {                                  \
    ::midhmi::test::note_allocation();                                                                     \
    *p = __libc_memalign(a, n);                                                                            \
    return *p ? 0 : 12;                                                                                    \
  }                                                                                                        \
  extern "C" void free(void* p) { __libc_free(p); }
#else
// AddressSanitizer owns malloc and operator new (replacing only some of the
// operator new overloads mixes its allocations with ours: "alloc-dealloc
// mismatch"), so nothing is counted and the counting tests skip.
#define MIDHMI_DEFINE_ALLOCATION_COUNTER
#endif
