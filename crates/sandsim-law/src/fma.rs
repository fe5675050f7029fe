//! The kernel's multiply-add, fused or not as the loop it is inlined into
//! is compiled.

/// Multiply-add, fused where the CPU has FMA (one rounding), plain otherwise
/// (a fused `mul_add` without hardware support is a slow library call).
#[inline(always)]
pub(crate) fn madd<const FUSED: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FUSED {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}
