//! The one dispatch over the arm types a run can have: the paper's closed form (3 joints) and
//! rigid-body arms of 1..=[`MAX_JOINTS`] joints. Everything in the loop is monomorphised for its
//! model type and joint count (fixed-size matrices on the stack, no allocation), so a front that
//! holds "a run of whatever arm the scenario names" holds one value of [`ByArm`] and reaches the
//! typed value inside through a visitor, once per call. The list of joint counts is written
//! once, in the `arm_types!` invocation at the end of this file; every front (CLI commands,
//! bench, C ABI, Python) goes through the types generated here.
//!
//! `ByArm<F>` holds one `F::Of<R, N>` for whichever arm type `R` with `N` joints it is: a model
//! ([`Models`]), a built run, an online block, a plant... A family ([`ArmFamily`]) names what
//! is held; a visitor is generic code called once with the concrete type.

use std::marker::PhantomData;

use ftc_dynamics::{Model, ModelError};

use super::{MismatchedModel, Puma560Akb, RigidBodyArm, RobotModel};

/// A robot model type runs are built on: what the loop needs of a nominal model and a plant
/// model, for any joint count.
pub trait Arm<const N: usize>: RobotModel<N> + MismatchedModel + Clone + Send + Sync + 'static {}

impl<T, const N: usize> Arm<N> for T where T: RobotModel<N> + MismatchedModel + Clone + Send + Sync + 'static {}

/// What a [`ByArm`] holds for an arm type `R` with `N` joints.
pub trait ArmFamily {
    /// The held type for the model type `R` of `N` joints.
    type Of<R: Arm<N>, const N: usize>;
}

/// The models themselves: `ByArm<Models>` is an arm ready to build runs on.
pub struct Models;

impl ArmFamily for Models {
    type Of<R: Arm<N>, const N: usize> = R;
}

/// Several values of one arm type, in order: what consecutive values of the same variant group
/// into ([`ByArm::group_consecutive`]), e.g. sweep cases that run in lockstep.
pub struct Several<F>(PhantomData<F>);

impl<F: ArmFamily> ArmFamily for Several<F> {
    type Of<R: Arm<N>, const N: usize> = Vec<F::Of<R, N>>;
}

/// Generic code over a held value, taking it.
pub trait ArmVisitor<F: ArmFamily> {
    /// What the visit returns, the same for every arm type.
    type Output;
    /// Called once, with the concrete arm type.
    fn visit<R: Arm<N>, const N: usize>(self, value: F::Of<R, N>) -> Self::Output;
}

/// Generic code over a held value, by reference.
pub trait ArmVisitorRef<F: ArmFamily> {
    /// What the visit returns, the same for every arm type.
    type Output;
    /// Called once, with the concrete arm type.
    fn visit<R: Arm<N>, const N: usize>(self, value: &F::Of<R, N>) -> Self::Output;
}

/// Generic code over a held value, by mutable reference.
pub trait ArmVisitorMut<F: ArmFamily> {
    /// What the visit returns, the same for every arm type.
    type Output;
    /// Called once, with the concrete arm type.
    fn visit<R: Arm<N>, const N: usize>(self, value: &mut F::Of<R, N>) -> Self::Output;
}

/// Turns the value of one family into the value of another for the same arm type (an arm
/// into a built run, a built run into its online block); may fail.
pub trait ArmMap<F: ArmFamily, G: ArmFamily> {
    /// Why a value could not be mapped.
    type Error;
    /// Called once, with the concrete arm type.
    fn map<R: Arm<N>, const N: usize>(self, value: F::Of<R, N>) -> Result<G::Of<R, N>, Self::Error>;
}

/// Generic code over a joint count alone (no model type), for fronts that use the rigid-body
/// engine's fixed-size model directly.
pub trait JointCountVisitor {
    /// What the visit returns, the same for every joint count.
    type Output;
    /// Called once, with the concrete joint count.
    fn visit<const N: usize>(self) -> Self::Output;
}

/// A robot as runs need it, resolved from a scenario's `[robot]` or a command line.
#[derive(Clone, Debug)]
pub enum Robot {
    /// The explicit closed form of Armstrong, Khatib and Burdick: the paper's 3-joint PUMA 560.
    ClosedFormAkb,
    /// A model of the rigid-body engine (built-in, DH, URDF or MJCF; joints locked).
    RigidBody(Model),
}

/// Why a robot cannot be made into an arm of a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ArmError {
    /// The model has no joint, or more than runs support.
    #[error("robot '{name}' has {joints} joints after locking; runs support 1..={max}", max = MAX_JOINTS)]
    JointCount {
        /// The model's name.
        name: String,
        /// Its joint count.
        joints: usize,
    },
    /// The engine refused the fixed-size model.
    #[error(transparent)]
    Model(#[from] ModelError),
}

impl Robot {
    /// Joint count.
    pub fn dof(&self) -> usize {
        match self {
            Robot::ClosedFormAkb => 3,
            Robot::RigidBody(m) => m.dof(),
        }
    }

    /// The model's name (`puma560-akb` for the closed form).
    pub fn name(&self) -> &str {
        match self {
            Robot::ClosedFormAkb => "puma560-akb",
            Robot::RigidBody(m) => m.name(),
        }
    }
}

/// Declares [`ByArm`] with one variant per arm type and every match over them, from the one
/// list of joint counts (`$d` is a `$`, so that the macros declared here can have arguments).
macro_rules! arm_types {
    ($d:tt; $($n:literal => $variant:ident),* $(,)?) => {
        /// `$body` with `$x` bound to the value a [`ByArm`] holds, monomorphised for each arm
        /// type: the expression form of a visitor, for fronts with many small operations (the
        /// C ABI). `with_arm!(&mut run, r => r.online.reset())`.
        #[macro_export]
        macro_rules! with_arm {
            ($d value:expr, $d x:ident => $d body:expr) => {
                match $d value {
                    $crate::robot::ByArm::ClosedFormAkb($d x) => $d body,
                    $($crate::robot::ByArm::$variant($d x) => $d body,)*
                }
            };
        }

        /// The same variant of another [`ByArm`], holding `$body` made from the held value `$x`:
        /// the expression form of [`ArmMap`]. `map_arm!(run, r => r.online)`.
        #[macro_export]
        macro_rules! map_arm {
            ($d value:expr, $d x:ident => $d body:expr) => {
                match $d value {
                    $crate::robot::ByArm::ClosedFormAkb($d x) => $crate::robot::ByArm::ClosedFormAkb($d body),
                    $($crate::robot::ByArm::$variant($d x) => $crate::robot::ByArm::$variant($d body),)*
                }
            };
        }

        /// Most joints a run can have.
        pub const MAX_JOINTS: usize = [$($n),*].len();

        /// One `F::Of<R, N>` for whichever arm type it is.
        // A front holds one of these per run or handle; boxing variants would only add an
        // indirection to every step.
        #[allow(clippy::large_enum_variant)]
        pub enum ByArm<F: ArmFamily> {
            /// The paper's closed-form PUMA 560 (3 joints).
            ClosedFormAkb(F::Of<Puma560Akb, 3>),
            $(
                #[doc = concat!("A rigid-body arm of ", stringify!($n), " joints.")]
                $variant(F::Of<RigidBodyArm<$n>, $n>),
            )*
        }

        impl<F: ArmFamily> ByArm<F> {
            /// `v` on the held value, monomorphised for its arm type.
            pub fn visit<V: ArmVisitor<F>>(self, v: V) -> V::Output {
                match self {
                    ByArm::ClosedFormAkb(x) => v.visit::<Puma560Akb, 3>(x),
                    $(ByArm::$variant(x) => v.visit::<RigidBodyArm<$n>, $n>(x),)*
                }
            }

            /// `v` on a reference to the held value.
            pub fn visit_ref<V: ArmVisitorRef<F>>(&self, v: V) -> V::Output {
                match self {
                    ByArm::ClosedFormAkb(x) => v.visit::<Puma560Akb, 3>(x),
                    $(ByArm::$variant(x) => v.visit::<RigidBodyArm<$n>, $n>(x),)*
                }
            }

            /// `v` on a mutable reference to the held value.
            pub fn visit_mut<V: ArmVisitorMut<F>>(&mut self, v: V) -> V::Output {
                match self {
                    ByArm::ClosedFormAkb(x) => v.visit::<Puma560Akb, 3>(x),
                    $(ByArm::$variant(x) => v.visit::<RigidBodyArm<$n>, $n>(x),)*
                }
            }

            /// The same variant holding `m` of the held value.
            pub fn map<G: ArmFamily, M: ArmMap<F, G>>(self, m: M) -> Result<ByArm<G>, M::Error> {
                Ok(match self {
                    ByArm::ClosedFormAkb(x) => ByArm::ClosedFormAkb(m.map::<Puma560Akb, 3>(x)?),
                    $(ByArm::$variant(x) => ByArm::$variant(m.map::<RigidBodyArm<$n>, $n>(x)?),)*
                })
            }

            /// Consecutive values of the same arm type, gathered in order.
            pub fn group_consecutive(values: impl IntoIterator<Item = Self>) -> Vec<ByArm<Several<F>>> {
                let mut out: Vec<ByArm<Several<F>>> = Vec::new();
                for value in values {
                    match (out.last_mut(), value) {
                        (Some(ByArm::ClosedFormAkb(group)), ByArm::ClosedFormAkb(x)) => group.push(x),
                        $((Some(ByArm::$variant(group)), ByArm::$variant(x)) => group.push(x),)*
                        (_, ByArm::ClosedFormAkb(x)) => out.push(ByArm::ClosedFormAkb(vec![x])),
                        $((_, ByArm::$variant(x)) => out.push(ByArm::$variant(vec![x])),)*
                    }
                }
                out
            }
        }

        impl Robot {
            /// The arm of runs on this robot: the closed form, or the engine's fixed-size model.
            pub fn arm(&self) -> Result<ByArm<Models>, ArmError> {
                match self {
                    Robot::ClosedFormAkb => Ok(ByArm::ClosedFormAkb(Puma560Akb::new())),
                    Robot::RigidBody(m) => match m.dof() {
                        $($n => Ok(ByArm::$variant(RigidBodyArm::<$n>::new(m)?)),)*
                        joints => Err(ArmError::JointCount { name: m.name().to_string(), joints }),
                    },
                }
            }
        }

        /// `v` for the joint count `n`; None outside 1..=MAX_JOINTS.
        pub fn visit_joint_count<V: JointCountVisitor>(n: usize, v: V) -> Option<V::Output> {
            match n {
                $($n => Some(v.visit::<$n>()),)*
                _ => None,
            }
        }
    };
}

arm_types!($; 1 => RigidBody1, 2 => RigidBody2, 3 => RigidBody3, 4 => RigidBody4, 5 => RigidBody5, 6 => RigidBody6, 7 => RigidBody7);

#[cfg(test)]
mod tests {
    use super::*;

    struct Dof;
    impl ArmVisitorRef<Models> for Dof {
        type Output = usize;
        fn visit<R: Arm<N>, const N: usize>(self, _: &R) -> usize {
            N
        }
    }

    struct Count;
    impl JointCountVisitor for Count {
        type Output = usize;
        fn visit<const N: usize>(self) -> usize {
            N
        }
    }

    #[test]
    fn every_joint_count_reaches_its_own_type() {
        let puma = ftc_dynamics::builtin("panda").unwrap();
        for locked in 0..puma.dof() {
            let locks: Vec<(usize, f64)> = (0..locked).map(|j| (j, 0.0)).collect();
            let robot = Robot::RigidBody(if locks.is_empty() { puma.clone() } else { puma.lock(&locks).unwrap() });
            let want = puma.dof() - locked;
            assert_eq!(robot.arm().unwrap().visit_ref(Dof), want);
            assert_eq!(visit_joint_count(want, Count), Some(want));
        }
        assert_eq!(Robot::ClosedFormAkb.arm().unwrap().visit_ref(Dof), 3);
        assert_eq!(visit_joint_count(0, Count), None);
        assert_eq!(visit_joint_count(MAX_JOINTS + 1, Count), None);
        assert_eq!(MAX_JOINTS, 7);
    }

    #[test]
    fn consecutive_values_of_one_type_are_grouped_in_order() {
        let akb = || Robot::ClosedFormAkb.arm().unwrap();
        let six = || Robot::RigidBody(ftc_dynamics::builtin("puma560").unwrap()).arm().unwrap();
        let groups = ByArm::group_consecutive([akb(), akb(), six(), akb()]);
        let sizes: Vec<(usize, usize)> = groups
            .iter()
            .map(|g| match g {
                ByArm::ClosedFormAkb(v) => (3, v.len()),
                ByArm::RigidBody6(v) => (6, v.len()),
                _ => (0, 0),
            })
            .collect();
        assert_eq!(sizes, [(3, 2), (6, 1), (3, 1)]);
    }
}
