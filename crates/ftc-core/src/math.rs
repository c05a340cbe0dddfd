//! Signed powers, sign and saturation as the spec defines them (SPEC, notation).

/// `sign(x)` with `sign(0) = 0` (unlike `f64::signum`, which gives 1 for +0.0).
#[inline(always)]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Boundary-layer saturation `sat_c(s) = s / (|s| + c)` of (58).
#[inline(always)]
pub fn sat(s: f64, c: f64) -> f64 {
    s / (s.abs() + c)
}

/// Slotine and Li's saturation `sat(s / phi)` (Applied Nonlinear Control, 1991, section 7.2):
/// s / phi inside the boundary layer |s| <= phi, sign(s) outside.
#[inline(always)]
pub fn sat_layer(s: f64, phi: f64) -> f64 {
    (s / phi).clamp(-1.0, 1.0)
}

/// A fixed exponent `p`, classified once so that the common fractional powers of the paper
/// (1/2, 3/4, 3/2, 5/2, 7/4, 1/3, 4/3, ...) cost a square or cube root instead of `powf`.
/// The sample loop evaluates dozens of these per millisecond of simulated time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Power {
    p: f64,
    kind: PowerKind,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum PowerKind {
    Zero,
    One,
    Two,
    Quarter,
    Half,
    ThreeQuarters,
    FiveQuarters,
    ThreeHalves,
    SevenQuarters,
    FiveHalves,
    Third,
    FourThirds,
    MinusThird,
    General,
}

impl Power {
    /// `p` classified once; an exponent within a few ulp of a tabled one takes its fast path.
    pub fn new(p: f64) -> Self {
        use PowerKind::*;
        let table: [(f64, PowerKind); 13] = [
            (0.0, Zero),
            (1.0, One),
            (2.0, Two),
            (0.25, Quarter),
            (0.5, Half),
            (0.75, ThreeQuarters),
            (1.25, FiveQuarters),
            (1.5, ThreeHalves),
            (1.75, SevenQuarters),
            (2.5, FiveHalves),
            (1.0 / 3.0, Third),
            (4.0 / 3.0, FourThirds),
            (-1.0 / 3.0, MinusThird),
        ];
        // 1/gam - 1 for gam = 0.75 is 0.33333333333333326, not 1/3: accept a few ulp.
        let kind = table
            .iter()
            .find(|(q, _)| (p - q).abs() <= 8.0 * f64::EPSILON * q.abs().max(1.0))
            .map(|(_, k)| *k)
            .unwrap_or(General);
        Self { p, kind }
    }

    /// The exponent `p` as given.
    pub fn exponent(&self) -> f64 {
        self.p
    }

    /// `|x|^p` for `x >= 0` is the caller's promise; negative `x` is taken by magnitude.
    #[inline(always)]
    pub fn abs_pow(&self, x: f64) -> f64 {
        use PowerKind::*;
        let a = x.abs();
        match self.kind {
            Zero => 1.0,
            One => a,
            Two => a * a,
            Quarter => a.sqrt().sqrt(),
            Half => a.sqrt(),
            ThreeQuarters => {
                let s = a.sqrt();
                s * s.sqrt()
            }
            FiveQuarters => a * a.sqrt().sqrt(),
            ThreeHalves => a * a.sqrt(),
            SevenQuarters => {
                let s = a.sqrt();
                a * s * s.sqrt()
            }
            FiveHalves => a * a * a.sqrt(),
            Third => a.cbrt(),
            FourThirds => a * a.cbrt(),
            MinusThird => 1.0 / a.cbrt(),
            General => a.powf(self.p),
        }
    }

    /// Signed power `[x]^p = |x|^p sign(x)`; zero at zero whatever `p`.
    #[inline(always)]
    pub fn signed(&self, x: f64) -> f64 {
        if x == 0.0 {
            0.0
        } else if x > 0.0 {
            self.abs_pow(x)
        } else {
            -self.abs_pow(x)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_of_zero_is_zero() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(3.0), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
    }

    #[test]
    fn fast_powers_match_powf() {
        let exps = [0.0, 1.0, 2.0, 0.25, 0.5, 0.75, 1.25, 1.5, 1.75, 2.5, 1.0 / 0.75 - 1.0, 1.0 / 0.75, 1.0 - 1.0 / 0.75, 1.4, 9.0 / 7.0];
        for &p in &exps {
            let pw = Power::new(p);
            for &x in &[1e-12, 3e-5, 0.1, 0.7, 1.0, 2.3, 17.0, 1e6] {
                let want = f64::powf(x, p);
                let got = pw.abs_pow(x);
                assert!((got - want).abs() <= 4e-15 * want.abs(), "p={p} x={x}: {got} vs {want}");
                assert_eq!(pw.signed(-x), -got);
            }
            assert_eq!(pw.signed(0.0), 0.0);
        }
    }

    #[test]
    fn classification_picks_fast_paths() {
        assert_eq!(Power::new(1.0 / 0.75 - 1.0).kind, PowerKind::Third);
        assert_eq!(Power::new(0.5).kind, PowerKind::Half);
        assert_eq!(Power::new(1.4).kind, PowerKind::General);
    }
}
