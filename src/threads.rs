//! How many threads a kernel may use.
//!
//! Every kernel runs on the calling thread unless its options say otherwise: [`Threads`]'s
//! default is one, so results, timings and memory do not depend on the machine, and a caller
//! that runs many kernels at once (a property-test campaign, a parameter sweep) keeps its cores
//! for itself. A kernel that can use more says so in its options and gives the same result (bit
//! for bit where its doc says so) on any number.
//!
//! # Which kernels, and how
//! The Matrix Market reader parses on scoped threads of its own (`io::MtxReadOptions`). The
//! dense kernels with a `threads` option (`control::CareOptions`, `linalg::LyapunovOptions`)
//! hand it to faer as its parallelism ([`Threads::par`]) for their
//! O(n³) work — factorizations, inverses, products and eigenvalues — on rayon's global pool;
//! this needs the `parallel` feature (on with `cli`), without which they run on one thread.
//! Their answers on more threads agree with one thread's to rounding, not bit for bit (faer's
//! blocked factorizations split their updates differently). The FE eigensolver
//! (`fe::eigen::ModeOptions`) hands its threads to faer's sparse numeric Cholesky
//! factorisations only; its solves and block products, a few columns wide, stay on the calling
//! thread.
//!
//! What a kernel leaves to faer's defaults (operator products and convenience methods on
//! matrices of a few hundred entries and more; all of `control::dare`'s doubling) follows
//! faer's global parallelism,
//! `faer::set_global_parallelism`: one thread unless faer's `rayon` feature is on — which the
//! `parallel` feature, or any other crate of the build, turns on, and which makes faer's default
//! every core. A program that wants one thread everywhere sets
//! `faer::set_global_parallelism(faer::Par::Seq)` once; the `flexspace` binary sets it to its
//! `--threads`.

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

    /// faer's parallelism for this many threads: `Par::Seq` for one, else faer's rayon
    /// parallelism of this degree (on rayon's global pool); `Par::Seq` without the `parallel`
    /// feature.
    pub fn par(self) -> faer::Par {
        #[cfg(feature = "parallel")]
        if self.get() > 1 {
            return faer::Par::rayon(self.get());
        }
        faer::Par::Seq
    }

    /// The number.
    pub fn get(self) -> usize {
        self.0.get()
    }
}
