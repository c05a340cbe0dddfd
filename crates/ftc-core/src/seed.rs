//! Seeds in scenario files. A seed is any u64, but TOML's integers are signed 64-bit, so a
//! seed above 2^63 - 1 (half of what a campaign draws) is written as a string of its digits and
//! read back from either form: a drawn run shown as a file reruns to the same bits.

use std::fmt;

use serde::de::{self, Visitor};
use serde::{Deserializer, Serializer};

/// `#[serde(with = "crate::seed")]` on a u64 seed.
pub fn serialize<S: Serializer>(seed: &u64, s: S) -> Result<S::Ok, S::Error> {
    if *seed <= i64::MAX as u64 {
        s.serialize_u64(*seed)
    } else {
        s.serialize_str(&seed.to_string())
    }
}

/// A whole number 0..=u64::MAX, as an integer or a string of decimal digits.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    d.deserialize_any(SeedVisitor)
}

const ALLOWED: &str = "a whole number from 0 to 18446744073709551615 (above 9223372036854775807 as a string of its digits)";

struct SeedVisitor;

impl Visitor<'_> for SeedVisitor {
    type Value = u64;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(ALLOWED)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<u64, E> {
        Ok(v)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<u64, E> {
        u64::try_from(v).map_err(|_| E::custom(format!("seed {v}: expected {ALLOWED}")))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<u64, E> {
        v.parse().map_err(|_| E::custom(format!("seed {v:?}: expected {ALLOWED}")))
    }
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Serialize, Deserialize, Debug, PartialEq)]
    struct Noise {
        #[serde(with = "crate::seed")]
        seed: u64,
    }

    #[test]
    fn every_seed_survives_toml_and_json() {
        for seed in [0, 7, i64::MAX as u64, i64::MAX as u64 + 1, 9_838_325_352_773_594_424, u64::MAX] {
            let n = Noise { seed };
            let text = toml::to_string(&n).unwrap();
            assert_eq!(toml::from_str::<Noise>(&text).unwrap(), n, "{text}");
            assert_eq!(serde_json::from_str::<Noise>(&serde_json::to_string(&n).unwrap()).unwrap(), n);
        }
        assert_eq!(toml::to_string(&Noise { seed: 7 }).unwrap().trim(), "seed = 7");
    }

    #[test]
    fn a_bad_seed_is_named_with_what_is_allowed() {
        for bad in ["seed = -3", "seed = \"12x\"", "seed = \"18446744073709551616\"", "seed = 1.5"] {
            let e = toml::from_str::<Noise>(bad).unwrap_err().to_string();
            assert!(e.contains("0 to 18446744073709551615"), "{bad}: {e}");
        }
    }
}
