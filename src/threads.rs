//! How many threads a kernel may use.
//!
//! Every kernel runs on the calling thread unless its options say otherwise: [`Threads`]'s
//! default is one, so results, timings and memory do not depend on the machine, and a caller
//! that runs many kernels at once (a property-test campaign, a parameter sweep) keeps its cores
//! for itself. A kernel that can use more says so in its options and gives the same result (bit
//! for bit where its doc says so) on any number.

/// The number of threads a kernel may use: at least one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Threads(std::num::NonZeroUsize);

impl Default for Threads {
    /// One thread: the caller's.
    fn default() -> Self {
        Threads(std::num::NonZeroUsize::MIN)
    }
}

impl Threads {
    /// `n` threads; 0 means as many as the machine offers ([`Threads::available`]).
    pub fn new(n: usize) -> Self {
        match std::num::NonZeroUsize::new(n) {
            Some(n) => Threads(n),
            None => Self::available(),
        }
    }

    /// As many threads as the machine offers (`std::thread::available_parallelism`, one when
    /// that is unknown).
    pub fn available() -> Self {
        Threads(std::thread::available_parallelism().unwrap_or(std::num::NonZeroUsize::MIN))
    }

    /// The number.
    pub fn get(self) -> usize {
        self.0.get()
    }
}
