// Transparent huge pages for the large work arrays (private header).
//
// With THP in "madvise" mode (Debian's default), every fresh 4 KiB page costs a page fault on
// first touch, and in a VM a fault is several microseconds: the 1.1M recipe touched ~1.2 GB of
// fresh memory, ~300K faults, 2.5 s of system time. A 2 MiB page needs one fault instead of 512
// and one TLB entry for the gathers instead of 512. The hint must come after the allocation and
// before the first write (the kernel only backs untouched ranges with huge pages); it changes
// nothing but speed, and does nothing where THP is off or always on, or off Linux.
#pragma once

#include <cstddef>
#include <vector>

namespace meshdenoise::detail {

/// Marks the whole 2 MiB pages inside [data, data + bytes) for huge pages; ranges below 4 MiB
/// are left alone.
void advise_huge_pages(const void* data, std::size_t bytes);

/// v.resize(n); where that needs new storage, the storage is fresh and hinted, and v's earlier
/// contents are dropped (callers fill v after this).
template <class T>
void resize_with_huge_pages(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
  }
  v.resize(n);
}

/// The same with every element set to `value` (one pass: no default fill first).
template <class T>
void resize_with_huge_pages(std::vector<T>& v, std::size_t n, const T& value) {
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
  }
  v.assign(n, value);
}

}  // namespace meshdenoise::detail
