//! Large buffers that queries read from scattered places.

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
