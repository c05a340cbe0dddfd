//! Numbers, angles and orientations in MJCF, with `<compiler angle
//! eulerseq>` applied as MuJoCo applies them. MuJoCo's default angle unit
//! is the **degree** (for `euler`, `axisangle`, and hinge `range`/`ref`);
//! quaternions are `w x y z` and are normalised.

use nalgebra::{Matrix3, Rotation3, Unit, UnitQuaternion, Vector3};

use super::tree::El;
use crate::error::ModelError;

/// The `<compiler>` settings that change how numbers are read.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Units {
    pub degree: bool,
    /// `eulerseq`: axis index per rotation, and whether it rotates with the
    /// frame (lowercase, intrinsic) or stays fixed (uppercase, extrinsic).
    pub eulerseq: [(usize, bool); 3],
}

impl Default for Units {
    fn default() -> Self {
        Units { degree: true, eulerseq: [(0, true), (1, true), (2, true)] }
    }
}

impl Units {
    pub fn angle(&self, v: f64) -> f64 {
        if self.degree {
            v.to_radians()
        } else {
            v
        }
    }

    pub fn set_eulerseq(&mut self, el: &El, s: &str) -> Result<(), ModelError> {
        let bad = || el.err(format!("eulerseq=\"{s}\": give three of x y z X Y Z, e.g. xyz"));
        let chars: Vec<char> = s.chars().collect();
        if chars.len() != 3 {
            return Err(bad());
        }
        for (i, c) in chars.iter().enumerate() {
            let axis = match c.to_ascii_lowercase() {
                'x' => 0,
                'y' => 1,
                'z' => 2,
                _ => return Err(bad()),
            };
            self.eulerseq[i] = (axis, c.is_ascii_lowercase());
        }
        Ok(())
    }
}

/// `n` finite numbers from attribute `key`'s value `v`.
pub(crate) fn numbers(el: &El, key: &str, v: &str, n: usize) -> Result<Vec<f64>, ModelError> {
    let parsed: Result<Vec<f64>, _> = v.split_whitespace().map(str::parse::<f64>).collect();
    match parsed {
        Ok(x) if x.len() == n && x.iter().all(|x| x.is_finite()) => Ok(x),
        _ => Err(el.err(format!("{key}=\"{v}\": expected {n} finite number{}", if n == 1 { "" } else { "s" }))),
    }
}

/// One finite number from attribute `key`'s value `v`, `default` if absent.
pub(crate) fn num(el: &El, key: &str, v: Option<&str>, default: f64) -> Result<f64, ModelError> {
    v.map_or(Ok(default), |v| numbers(el, key, v, 1).map(|x| x[0]))
}

pub(crate) fn vec3(el: &El, key: &str, v: Option<&str>) -> Result<Vector3<f64>, ModelError> {
    match v {
        Some(v) => Ok(Vector3::from_column_slice(&numbers(el, key, v, 3)?)),
        None => Ok(Vector3::zeros()),
    }
}

fn unit(el: &El, key: &str, v: Vector3<f64>) -> Result<Unit<Vector3<f64>>, ModelError> {
    Unit::try_new(v, 1e-12).ok_or_else(|| el.err(format!("{key}: the vector {:?} has no direction", [v.x, v.y, v.z])))
}

/// The rotation an element's `quat`, `axisangle`, `euler`, `xyaxes` or
/// `zaxis` gives (at most one of them; identity if none), from `get` (the
/// element's attribute, or its default class's for classes that set them).
pub(crate) fn orientation<'a>(el: &El, units: &Units, get: impl Fn(&str) -> Option<&'a str>) -> Result<Matrix3<f64>, ModelError> {
    let keys = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];
    let given: Vec<(&str, &str)> = keys.iter().filter_map(|k| get(k).map(|v| (*k, v))).collect();
    let (key, v) = match given.as_slice() {
        [] => return Ok(Matrix3::identity()),
        [one] => *one,
        many => return Err(el.err(format!("gives {} orientations ({}); MuJoCo takes one", many.len(), many.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ")))),
    };
    let q = match key {
        "quat" => {
            let x = numbers(el, key, v, 4)?;
            let q = nalgebra::Quaternion::new(x[0], x[1], x[2], x[3]);
            if q.norm() < 1e-12 {
                return Err(el.err(format!("quat=\"{v}\": a zero quaternion is no rotation")));
            }
            UnitQuaternion::from_quaternion(q)
        }
        "axisangle" => {
            let x = numbers(el, key, v, 4)?;
            UnitQuaternion::from_axis_angle(&unit(el, key, Vector3::new(x[0], x[1], x[2]))?, units.angle(x[3]))
        }
        "euler" => {
            let x = numbers(el, key, v, 3)?;
            let mut q = UnitQuaternion::identity();
            for (i, &(axis, moving)) in units.eulerseq.iter().enumerate() {
                let r = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(Vector3::ith(axis, 1.0)), units.angle(x[i]));
                q = if moving { q * r } else { r * q };
            }
            q
        }
        "xyaxes" => {
            let x = numbers(el, key, v, 6)?;
            let ex = unit(el, key, Vector3::new(x[0], x[1], x[2]))?.into_inner();
            let y = Vector3::new(x[3], x[4], x[5]);
            let ey = unit(el, key, y - ex * ex.dot(&y))?.into_inner();
            return Ok(Matrix3::from_columns(&[ex, ey, ex.cross(&ey)]));
        }
        _ => {
            let z = unit(el, key, vec3(el, key, Some(v))?)?;
            UnitQuaternion::rotation_between(&Vector3::z(), &z).unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
        }
    };
    Ok(*Rotation3::from(q).matrix())
}
