//! Exact, unbounded sequence counts.

use std::fmt;

/// A non-negative integer of any size (little-endian 64-bit limbs).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Count(Vec<u64>);

impl Count {
    /// Zero.
    #[must_use]
    pub fn zero() -> Self {
        Self(Vec::new())
    }

    /// One.
    #[must_use]
    pub fn one() -> Self {
        Self(vec![1])
    }

    /// Whether the count is zero.
    #[must_use]
    pub fn is_zero(&self) -> bool {
        self.0.iter().all(|&l| l == 0)
    }

    /// Adds `other` in place.
    pub fn add(&mut self, other: &Count) {
        if self.0.len() < other.0.len() {
            self.0.resize(other.0.len(), 0);
        }
        let mut carry = 0u64;
        for (i, limb) in self.0.iter_mut().enumerate() {
            let (s1, c1) = limb.overflowing_add(other.0.get(i).copied().unwrap_or(0));
            let (s2, c2) = s1.overflowing_add(carry);
            *limb = s2;
            carry = u64::from(c1) + u64::from(c2);
            if carry == 0 && i >= other.0.len() {
                break;
            }
        }
        if carry > 0 {
            self.0.push(carry);
        }
    }

    /// The product with a small factor.
    #[must_use]
    pub fn times(&self, k: u64) -> Count {
        let mut out = Vec::with_capacity(self.0.len() + 1);
        let mut carry = 0u128;
        for &limb in &self.0 {
            let p = u128::from(limb) * u128::from(k) + carry;
            out.push(p as u64);
            carry = p >> 64;
        }
        if carry > 0 {
            out.push(carry as u64);
        }
        Count(out)
    }

    /// The product with `other`.
    #[must_use]
    pub fn mul(&self, other: &Count) -> Count {
        let mut out = vec![0u64; self.0.len() + other.0.len()];
        for (i, &a) in self.0.iter().enumerate() {
            let mut carry = 0u128;
            for (j, &b) in other.0.iter().enumerate() {
                let t = u128::from(a) * u128::from(b) + u128::from(out[i + j]) + carry;
                out[i + j] = t as u64;
                carry = t >> 64;
            }
            out[i + other.0.len()] = carry as u64;
        }
        while out.last() == Some(&0) {
            out.pop();
        }
        Count(out)
    }

    /// The quotient by a small divisor that divides the value exactly (the remainder is dropped).
    #[must_use]
    fn div_exact(&self, k: u64) -> Count {
        let mut out = self.0.clone();
        let mut rem = 0u128;
        for limb in out.iter_mut().rev() {
            let cur = (rem << 64) | u128::from(*limb);
            *limb = (cur / u128::from(k)) as u64;
            rem = cur % u128::from(k);
        }
        while out.last() == Some(&0) {
            out.pop();
        }
        Count(out)
    }

    /// The binomial coefficient C(n, k).
    #[must_use]
    pub fn binomial(n: u64, k: u64) -> Count {
        if k > n {
            return Count::zero();
        }
        // C(n-k+i, i) from C(n-k+i-1, i-1): each step's quotient is exact.
        (1..=k).fold(Count::one(), |c, i| c.times(n - k + i).div_exact(i))
    }

    /// The ways to interleave sequences of the given lengths: (Σ n)! / Π n!.
    #[must_use]
    pub fn multinomial(lengths: &[u64]) -> Count {
        let mut total = 0;
        let mut out = Count::one();
        for &n in lengths {
            total += n;
            out = out.mul(&Count::binomial(total, n));
        }
        out
    }

    /// The value if it fits in a `u64`.
    #[must_use]
    pub fn to_u64(&self) -> Option<u64> {
        match self.0.iter().rposition(|&l| l != 0) {
            None => Some(0),
            Some(0) => Some(self.0[0]),
            Some(_) => None,
        }
    }

    /// The value as a float (rounded), for ratios and sorting.
    #[must_use]
    pub fn to_f64(&self) -> f64 {
        self.0.iter().rev().fold(0.0, |acc, &l| acc * 18_446_744_073_709_551_616.0 + l as f64)
    }
}

impl From<u64> for Count {
    fn from(v: u64) -> Self {
        Self(vec![v])
    }
}

impl fmt::Display for Count {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const CHUNK: u64 = 10_000_000_000_000_000_000; // 10^19 < 2^64
        let mut limbs = self.0.clone();
        let mut chunks = Vec::new();
        while limbs.iter().any(|&l| l != 0) {
            let mut rem: u128 = 0;
            for limb in limbs.iter_mut().rev() {
                let cur = (rem << 64) | u128::from(*limb);
                *limb = (cur / u128::from(CHUNK)) as u64;
                rem = cur % u128::from(CHUNK);
            }
            chunks.push(rem as u64);
        }
        match chunks.split_last() {
            None => write!(f, "0"),
            Some((top, rest)) => {
                write!(f, "{top}")?;
                for c in rest.iter().rev() {
                    write!(f, "{c:019}")?;
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factorial_of_30_is_exact() {
        // n! by repeated addition: k·(k-1)! = (k-1)! added k times.
        let mut f = Count::one();
        for k in 2..=30u32 {
            let step = f.clone();
            for _ in 1..k {
                f.add(&step);
            }
        }
        assert_eq!(f.to_string(), "265252859812191058636308480000000");
        assert_eq!(f.times(31).to_string(), "8222838654177922817725562880000000");
        assert_eq!(f.to_u64(), None);
        assert_eq!(Count::zero().to_string(), "0");
        assert_eq!(Count::from(u64::MAX).to_string(), u64::MAX.to_string());
    }

    #[test]
    fn products_binomials_and_multinomials() {
        let f30 = (2..=30u64).fold(Count::one(), |f, k| f.times(k));
        let f20 = (2..=20u64).fold(Count::one(), |f, k| f.times(k));
        let f50 = (2..=50u64).fold(Count::one(), |f, k| f.times(k));
        assert_eq!(f30.mul(&f20).to_string(), "645334215311676394593146071296945369907200000000000");
        assert_eq!(Count::binomial(64, 32).to_string(), "1832624140942590534");
        assert_eq!(Count::binomial(5, 7), Count::zero());
        // 50! / (30! 20!) = C(50, 20).
        assert_eq!(Count::multinomial(&[30, 20]).mul(&f30).mul(&f20), f50);
        assert_eq!(Count::multinomial(&[1; 6]).to_string(), "720");
        assert_eq!(Count::zero().mul(&f30), Count::zero());
    }
}
