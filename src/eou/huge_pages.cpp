// See huge_pages.hpp.
#include "eou/huge_pages.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace eou {

namespace {

// madvise(advice) on the whole pages of `page` bytes inside [p, p + bytes); a refusal (the
// advice unknown to an old kernel, THP off) leaves the memory as it was: nothing to report.
[[maybe_unused]] void advise_pages(const void *p, std::size_t bytes, std::uintptr_t page,
                                   int advice) noexcept {
#if defined(__linux__)
    if (!p)
        return;
    const auto a = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t first = (a + page - 1) & ~(page - 1), last = (a + bytes) & ~(page - 1);
    if (last > first)
        (void)::madvise(reinterpret_cast<void *>(first), last - first, advice);
#else
    (void)p, (void)bytes, (void)page, (void)advice;
#endif
}

} // namespace

void advise_huge_pages(const void *p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
    if (bytes >= 2 * kHuge)
        advise_pages(p, bytes, kHuge, MADV_HUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}

void populate_pages(void *p, std::size_t bytes) noexcept {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    advise_pages(p, bytes, 4096, MADV_POPULATE_WRITE); // kernels before 5.14 refuse it
#else
    (void)p, (void)bytes;
#endif
}

} // namespace eou
