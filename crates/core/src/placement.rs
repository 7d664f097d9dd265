//! Where glibc's allocator puts the large arrays. Two settings (their measurements:
//! BENCHMARKS.md, "Thresholds"):
//!
//! - By default glibc raises its mmap threshold each time a large block is freed, so after
//!   the first neighbour-list rebuild the list's arrays are allocated in the brk heap, which
//!   then fragments. [`fix_mmap_threshold`] keeps every
//!   block of [`MMAP_THRESHOLD`] or more in a mapping of its own, returned on free.
//! - But a block in a mapping of its own starts at the same offset in its page as every
//!   other. The two dozen per-particle arrays, read together at the same index, then fall
//!   into the same L1 cache sets. [`in_heap`]
//!   allocates them together in the heap, staggered; they live for the whole run, so they
//!   do not fragment it.
//!
//! Elsewhere than glibc both are no-ops.

/// Blocks of this many bytes or more get a mapping of their own (after
/// [`fix_mmap_threshold`]).
pub const MMAP_THRESHOLD: usize = 128 * 1024;

/// Fix glibc's mmap threshold at [`MMAP_THRESHOLD`] (call it once, at start-up).
pub fn fix_mmap_threshold() {
    set_mmap_threshold(MMAP_THRESHOLD);
}

/// Run `allocate` with every block placed in the heap, then fix the threshold again.
pub fn in_heap<R>(allocate: impl FnOnce() -> R) -> R {
    set_mmap_threshold(1 << 30);
    let out = allocate();
    set_mmap_threshold(MMAP_THRESHOLD);
    out
}

/// Return to the system the free pages that the set-up left in the heap (its parsing and
/// generation temporaries: 1.5 MB for the 20,000-disc benchmark), which the run would
/// otherwise hold to its end.
#[cfg_attr(
    all(target_os = "linux", target_env = "gnu"),
    expect(unsafe_code, reason = "malloc_trim is a C call")
)]
pub fn release_free_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only hands free pages back (under the allocator's own lock).
    unsafe {
        libc::malloc_trim(0);
    }
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[expect(unsafe_code, reason = "mallopt is a C call")]
fn set_mmap_threshold(bytes: usize) {
    // SAFETY: mallopt only sets an allocator parameter (under the allocator's own lock).
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, bytes as libc::c_int);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn set_mmap_threshold(_bytes: usize) {}
