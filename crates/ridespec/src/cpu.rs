//! What the running CPU can do, for the hot loops that carry a second copy compiled for wider
//! vectors.
//!
//! The crate is built for baseline x86-64 (SSE2). A loop that gains from AVX2 is written once
//! and compiled twice: as is, and inside an `#[target_feature(enable = "avx2,fma")]` wrapper
//! called only when [`has_avx2_fma`] is true ([`multiversion!`] writes the pair). Both copies
//! use plain `a * b + c`, which Rust never contracts into a fused multiply-add, and the same
//! order of operations, so they give the same bits.
//!
//! It also holds [`SettleSimd`], the guard that leaves the vector registers clean after faer's
//! own wide kernels. It is the crate's one place with `unsafe` code.

/// Set by a test to run the baseline copies on a CPU that has AVX2, so that both copies are
/// compared. Tests running meanwhile get one copy or the other, which give the same bits.
#[cfg(test)]
pub(crate) static FORCE_BASELINE: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// Whether the CPU has AVX2 and FMA.
pub(crate) fn has_avx2_fma() -> bool {
    #[cfg(test)]
    if FORCE_BASELINE.load(std::sync::atomic::Ordering::Relaxed) {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Proof that the running CPU has AVX2 and FMA: only [`Avx2Fma::detect`] makes one, so code
/// holding one may run the AVX2 copy of a [`multiversion!`] function. A caller that steps
/// millions of times checks once and keeps the answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Avx2Fma(());

impl Avx2Fma {
    /// `Some` when the CPU has AVX2 and FMA.
    pub(crate) fn detect() -> Option<Avx2Fma> {
        has_avx2_fma().then_some(Avx2Fma(()))
    }
}

/// Defines a free function whose body is compiled twice, for baseline x86-64 and for AVX2,
/// and runs the AVX2 copy when the CPU has it. Everything the body calls in its hot loop must
/// be `#[inline(always)]`, so that it is compiled into each copy.
///
/// Written `fn name(args) { … }`, the function checks the CPU at each call. Written
/// `fn name[simd](args) { … }`, it takes a first argument `simd: Option<Avx2Fma>` (the caller's
/// [`Avx2Fma::detect`], kept) and runs the AVX2 copy when it is `Some`.
macro_rules! multiversion {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident[$simd:ident]($($arg:ident: $ty:ty),* $(,)?)
        $(-> $ret:ty)? $body:block
    ) => {
        $(#[$meta])*
        $vis fn $name(
            $simd: Option<$crate::cpu::Avx2Fma>,
            $($arg: $ty),*
        ) $(-> $ret)? {
            #[inline(always)]
            fn body($($arg: $ty),*) $(-> $ret)? $body
            #[cfg(target_arch = "x86_64")]
            {
                /// The body compiled for AVX2.
                ///
                /// # Safety
                /// The CPU must support AVX2 and FMA.
                #[target_feature(enable = "avx2,fma")]
                unsafe fn wide($($arg: $ty),*) $(-> $ret)? {
                    body($($arg),*)
                }
                if $simd.is_some() {
                    // SAFETY: an `Avx2Fma` exists only when the CPU reports AVX2 and FMA, all
                    // that `wide` requires.
                    return unsafe { wide($($arg),*) };
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            let _ = $simd;
            body($($arg),*)
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block
    ) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            $crate::cpu::multiversion! {
                #[inline(always)]
                fn dispatch[simd]($($arg: $ty),*) $(-> $ret)? $body
            }
            dispatch($crate::cpu::Avx2Fma::detect(), $($arg),*)
        }
    };
}
pub(crate) use multiversion;

/// Clears the upper halves of the vector registers when dropped (`vzeroupper`).
///
/// faer dispatches at run time to AVX2/AVX-512 kernels; after some of them the core is left in
/// the "dirty upper" state, and then every legacy-SSE instruction, which is all of this crate's
/// own code and libm as compiled for baseline x86-64, pays a merge penalty on the same thread.
/// Every function of [`crate::linalg`] that calls faer holds one of these, so the state is clean
/// again when it returns. Elsewhere it does nothing.
pub(crate) struct SettleSimd;

impl Drop for SettleSimd {
    #[inline]
    fn drop(&mut self) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the instruction exists on every CPU with AVX, checked just above. It zeroes
            // bits 128 and up of ymm0–15 and nothing else; `clobber_abi("C")` tells the compiler
            // that every caller-saved register (all vector registers on x86-64) may change, so no
            // live value is kept in them across it.
            unsafe {
                std::arch::asm!(
                    "vzeroupper",
                    clobber_abi("C"),
                    options(nomem, nostack, preserves_flags)
                );
            }
        }
    }
}
