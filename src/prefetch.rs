//! Software prefetch hints for the memory-latency-bound graph kernels.
//!
//! Written by hand because it is two lines of `core::arch`: no crate is needed. On targets
//! without a prefetch instruction the hint compiles to nothing.

/// Hints that `slice[i]` will be read soon. Never faults: an out-of-range `i` is ignored.
#[inline(always)]
pub(crate) fn read<T>(slice: &[T], i: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        if i < slice.len() {
            // SAFETY: the pointer is in bounds of `slice`; a prefetch has no other effect.
            unsafe {
                core::arch::x86_64::_mm_prefetch(
                    slice.as_ptr().add(i) as *const i8,
                    core::arch::x86_64::_MM_HINT_T0,
                );
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (slice, i);
    }
}
