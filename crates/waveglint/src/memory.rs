//! Large buffers that queries read from scattered places: huge pages behind
//! them, and the cache hint that asks for their lines ahead of the reads.

use std::alloc::{GlobalAlloc, Layout, System};

/// Bytes of one transparent huge page on x86_64 Linux.
const HUGE: usize = 2 << 20;

/// The whole huge pages inside `[start, start + len)`, as `[lo, hi)`.
fn huge_range(start: usize, len: usize) -> Option<(usize, usize)> {
    let (lo, hi) = (start.next_multiple_of(HUGE), (start + len) / HUGE * HUGE);
    (hi > lo).then_some((lo, hi))
}

/// Asks the kernel to back the whole huge pages inside `[start, start +
/// len)` with huge pages (Linux, transparent huge pages in `madvise` mode).
/// Pages not yet touched then fault in 2 MiB at a time: a renderer's
/// scattered reads of a large table miss the TLB far less often than with
/// 4 KiB pages, and filling it takes 1/512 of the page faults. Elsewhere,
/// or if the kernel declines, nothing changes.
fn advise_huge_pages(start: *const u8, len: usize) {
    #[cfg(target_os = "linux")]
    if let Some((lo, hi)) = huge_range(start as usize, len) {
        // SAFETY: [lo, hi) lies inside an allocation the caller holds;
        // MADV_HUGEPAGE changes how pages are backed, never their contents.
        unsafe { libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE) };
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (start, len);
}

/// A zeroed buffer of `n` f32s in huge pages ([`advise_huge_pages`]), asked
/// for before any page is touched, whichever allocator the program uses.
pub(crate) fn zeroed_in_huge_pages(n: usize) -> Vec<f32> {
    let v = vec![0f32; n];
    advise_huge_pages(v.as_ptr().cast(), 4 * n);
    v
}

/// The system allocator, with huge pages asked for behind every allocation
/// of at least [`HugePageAlloc::MIN_BYTES`] (heightfields, hierarchies, the
/// kernel lobe's tables, environment maps). glibc serves allocations that
/// large from a fresh `mmap` (until its threshold has grown past them), so
/// the advice precedes their first touch. Install it in a program with
///
/// ```ignore
/// #[global_allocator]
/// static ALLOC: waveglint::memory::HugePageAlloc = waveglint::memory::HugePageAlloc;
/// ```
///
/// as the `waveglint` program does (BENCHMARKS.md, "Table 1 on the AVX2
/// host, and huge pages …").
pub struct HugePageAlloc;

impl HugePageAlloc {
    /// Smaller allocations are left as the system makes them: they hold at
    /// most one whole huge page.
    pub const MIN_BYTES: usize = 2 * HUGE;

    fn advise(ptr: *mut u8, size: usize) -> *mut u8 {
        if !ptr.is_null() && size >= Self::MIN_BYTES {
            advise_huge_pages(ptr, size);
        }
        ptr
    }
}

// SAFETY: every call is passed to `System` unchanged; the advice only
// changes how the returned memory's pages are backed.
unsafe impl GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract for `alloc`, passed on.
        Self::advise(unsafe { System.alloc(layout) }, layout.size())
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract for `alloc_zeroed`, passed on.
        Self::advise(unsafe { System.alloc_zeroed(layout) }, layout.size())
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System` through this allocator.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller's contract for `realloc`, passed on.
        Self::advise(unsafe { System.realloc(ptr, layout, new_size) }, new_size)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    const MIB: usize = 1 << 20;

    #[test]
    fn the_advised_range_is_the_whole_huge_pages_inside() {
        assert_eq!(
            huge_range(3 * MIB + 16, 10 * MIB),
            Some((4 * MIB, 12 * MIB))
        );
        assert_eq!(huge_range(4 * MIB, 4 * MIB), Some((4 * MIB, 8 * MIB)));
        assert_eq!(huge_range(4 * MIB + 1, 4 * MIB), Some((6 * MIB, 8 * MIB)));
        assert_eq!(huge_range(MIB, 2 * MIB), None);
        assert_eq!(huge_range(0, HUGE - 1), None);
    }

    /// Through the allocator, large allocations keep their contents (and
    /// zeroed ones are zero); on Linux with transparent huge pages, the
    /// mapping of a large one carries the advice (`hg` in its `VmFlags`).
    #[test]
    fn large_allocations_are_advised_and_keep_their_contents() {
        let a = HugePageAlloc;
        let n = 16 * MIB;
        let layout = Layout::from_size_align(n, 64).unwrap();
        // SAFETY: a non-zero size; every pointer is freed with its layout.
        unsafe {
            let z = a.alloc_zeroed(layout);
            assert!(!z.is_null());
            assert!(std::slice::from_raw_parts(z, n).iter().all(|&b| b == 0));
            #[cfg(target_os = "linux")]
            if std::path::Path::new("/sys/kernel/mm/transparent_hugepage").exists() {
                let (lo, _) = huge_range(z as usize, n).unwrap();
                assert!(vm_flags_at(lo).split_whitespace().any(|f| f == "hg"));
            }
            for i in (0..n).step_by(4096) {
                *z.add(i) = (i / 4096) as u8;
            }
            let r = a.realloc(z, layout, 2 * n);
            assert!(!r.is_null());
            assert!((0..n).step_by(4096).all(|i| *r.add(i) == (i / 4096) as u8));
            a.dealloc(r, Layout::from_size_align(2 * n, 64).unwrap());
            let small = Layout::from_size_align(100, 8).unwrap();
            let p = a.alloc(small);
            assert!(!p.is_null());
            a.dealloc(p, small);
        }
    }

    /// The `VmFlags` line of the mapping that holds `addr`, from
    /// `/proc/self/smaps`.
    #[cfg(target_os = "linux")]
    fn vm_flags_at(addr: usize) -> String {
        let smaps = std::fs::read_to_string("/proc/self/smaps").unwrap();
        // A mapping's header line: `start-end perms offset dev inode path`.
        let range = |line: &str| {
            let (s, e) = line.split_once(' ')?.0.split_once('-')?;
            Some((
                usize::from_str_radix(s, 16).ok()?,
                usize::from_str_radix(e, 16).ok()?,
            ))
        };
        let mut inside = false;
        for line in smaps.lines() {
            if let Some((s, e)) = range(line) {
                inside = (s..e).contains(&addr);
            } else if let Some(flags) = line.strip_prefix("VmFlags:").filter(|_| inside) {
                return flags.to_string();
            }
        }
        panic!("no mapping holds {addr:#x}");
    }
}
