//! Large buffers that queries read from scattered places, and the cache
//! hint that asks for their lines ahead of the reads.

/// A zeroed buffer of `n` f32s whose pages the kernel is asked to back with
/// huge pages (Linux, transparent huge pages in `madvise` mode), before any
/// page is touched. A renderer's queries land anywhere on the per-texel
/// tables; with 4 KiB pages each one costs a few TLB misses per leaf row.
/// Elsewhere, or if the kernel declines, an ordinary buffer.
pub(crate) fn zeroed_in_huge_pages(n: usize) -> Vec<f32> {
    let v = vec![0f32; n];
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = v.as_ptr() as usize;
        let (lo, hi) = (start.next_multiple_of(HUGE), (start + 4 * n) / HUGE * HUGE);
        if hi > lo {
            // SAFETY: [lo, hi) lies inside the buffer, which stays allocated;
            // MADV_HUGEPAGE changes how pages are backed, never their contents.
            unsafe { libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE) };
        }
    }
    v
}

/// Asks the cache for the line that holds `at`.
#[inline(always)]
pub fn prefetch_line(at: *const u8) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // SAFETY: SSE is part of every x86_64 target, and a prefetch never
        // faults, whatever the address.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(at.cast()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = at;
}
