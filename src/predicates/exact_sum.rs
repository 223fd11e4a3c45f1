//! Exact sign of a mesh's signed volume: a superaccumulator (a long fixed-point integer) that
//! adds f64 values without rounding, fed with the exact expansion of every `det(a, b, c)`.
//! Used by the mesh checker (`mesh::check`) to decide whether a closed component is outward.
//!
//! Why: "outward" is decided by the sign of a closed component's volume, and an f64 sum can get
//! that sign wrong for thin or nearly flat components. `det(a, b, c)` is a sum of six triple
//! products of input coordinates; each triple product is exactly four f64 values by two levels
//! of the error-free product `a·b = p + e` (`e = fma(a, b, −p)`), which holds as long as no
//! product overflows or has a subnormal error term — guaranteed for coordinates in
//! [`super::ORIENT3D_RANGE`] (magnitudes in `[2^-280, 2^330]`: products of three are
//! below `2^990`, and every error term is a multiple of `2^-996`).
//!
//! The accumulator holds `Σ limb_i · 2^(32 i − BIAS)` with 32-bit digits kept in `i64` limbs;
//! carries are propagated every `2^20` additions (a limb then holds at most `2^20 · 2^32`).

/// Bit position of `2^0` (every f64 is a multiple of `2^-1074`).
const BIAS: i32 = 1088;
const LIMBS: usize = 72; // 72 · 32 = 2304 bits: up to 2^1216, room for carries above 2^1024.
const NORMALIZE_EVERY: u32 = 1 << 20;

/// An exact sum of f64 values.
#[derive(Clone, Debug)]
pub struct ExactSum {
    limbs: Vec<i64>,
    pending: u32,
}

impl Default for ExactSum {
    fn default() -> Self {
        Self::new()
    }
}

impl ExactSum {
    pub fn new() -> Self {
        ExactSum {
            limbs: vec![0; LIMBS],
            pending: 0,
        }
    }

    /// Adds `x` exactly. Precondition: `x` finite.
    pub fn add(&mut self, x: f64) {
        if x == 0.0 || !x.is_finite() {
            return;
        }
        let bits = x.to_bits();
        let neg = bits >> 63 == 1;
        let exp_field = ((bits >> 52) & 0x7ff) as i32;
        let frac = bits & ((1u64 << 52) - 1);
        // x = ±m · 2^e with m < 2^53.
        let (m, e) = if exp_field == 0 {
            (frac, -1074)
        } else {
            (frac | (1u64 << 52), exp_field - 1075)
        };
        let pos = (e + BIAS) as usize; // ≥ 14
        let (limb, shift) = (pos / 32, pos % 32);
        let wide = (m as u128) << shift; // < 2^85
        for k in 0..3 {
            let digit = ((wide >> (32 * k)) & 0xffff_ffff) as i64;
            if digit != 0 {
                if neg {
                    self.limbs[limb + k] -= digit;
                } else {
                    self.limbs[limb + k] += digit;
                }
            }
        }
        self.pending += 1;
        if self.pending >= NORMALIZE_EVERY {
            self.normalize();
        }
    }

    /// Adds the exact value of `a · b · c`.
    pub fn add_product3(&mut self, a: f64, b: f64, c: f64) {
        let p = a * b;
        let e = a.mul_add(b, -p);
        for x in [p, e] {
            let q = x * c;
            let r = x.mul_add(c, -q);
            self.add(q);
            self.add(r);
        }
    }

    /// Adds the exact value of `a · (b × c)`.
    pub fn add_det3(&mut self, a: [f64; 3], b: [f64; 3], c: [f64; 3]) {
        self.add_product3(a[0], b[1], c[2]);
        self.add_product3(-a[0], b[2], c[1]);
        self.add_product3(a[1], b[2], c[0]);
        self.add_product3(-a[1], b[0], c[2]);
        self.add_product3(a[2], b[0], c[1]);
        self.add_product3(-a[2], b[1], c[0]);
    }

    /// Adds another accumulator.
    pub fn merge(&mut self, o: &ExactSum) {
        self.normalize();
        let mut o = o.clone();
        o.normalize();
        for (a, b) in self.limbs.iter_mut().zip(&o.limbs) {
            *a += b;
        }
        self.normalize();
    }

    fn normalize(&mut self) {
        for i in 0..LIMBS - 1 {
            let carry = self.limbs[i] >> 32; // floor division by 2^32
            self.limbs[i] -= carry << 32;
            self.limbs[i + 1] += carry;
        }
        self.pending = 0;
    }

    /// The exact sign of the sum: -1, 0 or 1.
    pub fn signum(&mut self) -> i32 {
        self.normalize();
        // Lower limbs are now digits in [0, 2^32); the top limb carries the sign.
        let top = self.limbs[LIMBS - 1];
        if top != 0 {
            return top.signum() as i32;
        }
        if self.limbs.iter().any(|&l| l != 0) {
            1
        } else {
            0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cancellation_is_exact() {
        let mut s = ExactSum::new();
        s.add(1e300);
        s.add(1e-300);
        s.add(-1e300);
        assert_eq!(s.signum(), 1);
        s.add(-1e-300);
        assert_eq!(s.signum(), 0);
        s.add(-f64::MIN_POSITIVE / 4.0);
        assert_eq!(s.signum(), -1);
    }

    #[test]
    fn product_rounding_does_not_fool_it() {
        // (1 + 2^-30)^2 · (1 − 2^-30) rounds, the exact value minus a nearby float is nonzero.
        let a = 1.0 + 2f64.powi(-30);
        let c = 1.0 - 2f64.powi(-30);
        let mut s = ExactSum::new();
        s.add_product3(a, a, c);
        s.add(-(a * a * c));
        let f = a * a * c;
        // exact = 1 + 2^-30 − 2^-60 − 2^-90; f64 product loses the last term.
        assert!(f == 1.0 + 2f64.powi(-30) - 2f64.powi(-60));
        assert_eq!(s.signum(), -1);
    }

    #[test]
    fn many_additions_with_normalisation() {
        let mut s = ExactSum::new();
        for _ in 0..(3 * NORMALIZE_EVERY) {
            s.add(f64::MAX);
        }
        for _ in 0..(3 * NORMALIZE_EVERY) {
            s.add(-f64::MAX);
        }
        assert_eq!(s.signum(), 0);
        s.add(-5e-324);
        assert_eq!(s.signum(), -1);
    }
}
