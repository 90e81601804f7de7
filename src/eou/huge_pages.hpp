// Reserving the long sample arrays of a log in transparent huge pages (a hint to the kernel;
// values and results do not depend on it). Filling 80 MB of fresh 4 KiB pages costs ~20,000
// page faults; in 2 MiB pages ~40. On a virtual machine the faults were most of the reading time
// (README "Performance").
#pragma once

#include <cstddef>
#include <iterator>
#include <vector>

namespace eou {

// Asks for huge pages on the whole 2 MiB-aligned pages inside [p, p + bytes) when the range
// spans at least 4 MiB; nothing otherwise, or where the system has no such advice.
void advise_huge_pages(const void *p, std::size_t bytes) noexcept;

// Asks the kernel to allocate the pages of [p, p + bytes) now, on the calling thread (so that
// several threads can take the page faults of one long array); nothing where it cannot.
void populate_pages(void *p, std::size_t bytes) noexcept;

// v.reserve(n), with the new storage advised as above before anything is written to it (the
// elements are then moved in, so they too land in huge pages).
template <class T> void reserve_huge(std::vector<T> &v, std::size_t n) {
    if (n <= v.capacity())
        return;
    std::vector<T> fresh;
    fresh.reserve(n);
    advise_huge_pages(fresh.data(), n * sizeof(T));
    fresh.insert(fresh.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
    v.swap(fresh);
}

} // namespace eou
