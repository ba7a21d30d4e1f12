//! The binary's allocator policy (glibc only): fixed thresholds for memory returned to
//! the system.
//!
//! glibc raises its mmap threshold to the size of every large block freed (up to 32 MB),
//! after which blocks of that size come from the per-thread heaps, where freed space is
//! kept rather than returned. A shell run frees many 1–30 MB blocks (Krylov bases, factor
//! workspaces, the window modes) on two threads, so the resident set grew to 450–530 MB
//! for about 330 MB in use. With the thresholds fixed — blocks of 8 MB and more mapped and
//! unmapped on their own, heap tops above 64 MB trimmed — the same set-up peaks at
//! 330–360 MB; smaller fixed thresholds (2–4 MB) cost 0.5–0.7 s more system time in page
//! faults for little further saving.

/// Blocks at least this large are mapped on their own and returned when freed.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const MMAP_THRESHOLD: i32 = 8 << 20;
/// Free space at a heap's top beyond this is returned to the system.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const TRIM_THRESHOLD: i32 = 64 << 20;

/// Apply the policy; call before any thread starts.
pub fn apply() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator parameters; it is called before other threads
    // exist, with valid parameter numbers and values.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD);
        libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD);
    }
}
