//! The run types a handle can hold, mirroring `ftc_cli::robots::Ready` (the closed-form AKB
//! arm, and the rigid-body engine with 1..=7 joints): one enum per handle, one match per call,
//! and everything inside monomorphised for its joint count.

/// Declares `enum $name` with one variant per run type, each holding `$inner<Robot, N>`.
macro_rules! run_types {
    ($(#[$m:meta])* $name:ident, $inner:ident) => {
        $(#[$m])*
        // The handle holding the enum is boxed once; boxing the variants would only add an
        // indirection to every step.
        #[allow(clippy::large_enum_variant)]
        pub(crate) enum $name {
            Akb($inner<ftc_core::robot::Puma560Akb, 3>),
            R1($inner<ftc_core::robot::RigidBodyArm<1>, 1>),
            R2($inner<ftc_core::robot::RigidBodyArm<2>, 2>),
            R3($inner<ftc_core::robot::RigidBodyArm<3>, 3>),
            R4($inner<ftc_core::robot::RigidBodyArm<4>, 4>),
            R5($inner<ftc_core::robot::RigidBodyArm<5>, 5>),
            R6($inner<ftc_core::robot::RigidBodyArm<6>, 6>),
            R7($inner<ftc_core::robot::RigidBodyArm<7>, 7>),
        }
    };
}

/// `$body` with `$x` bound to the payload of whichever variant `$value` is.
macro_rules! dispatch {
    ($value:expr, $enum:ident, $x:ident => $body:expr) => {
        match $value {
            $enum::Akb($x) => $body,
            $enum::R1($x) => $body,
            $enum::R2($x) => $body,
            $enum::R3($x) => $body,
            $enum::R4($x) => $body,
            $enum::R5($x) => $body,
            $enum::R6($x) => $body,
            $enum::R7($x) => $body,
        }
    };
}

/// Maps a `Ready` to the same variant of `$to`, with `$body` built from the prepared run `$x`.
macro_rules! from_ready {
    ($value:expr, $to:ident, $x:ident => $body:expr) => {
        match $value {
            ftc_cli::robots::Ready::Akb($x) => $to::Akb($body),
            ftc_cli::robots::Ready::R1($x) => $to::R1($body),
            ftc_cli::robots::Ready::R2($x) => $to::R2($body),
            ftc_cli::robots::Ready::R3($x) => $to::R3($body),
            ftc_cli::robots::Ready::R4($x) => $to::R4($body),
            ftc_cli::robots::Ready::R5($x) => $to::R5($body),
            ftc_cli::robots::Ready::R6($x) => $to::R6($body),
            ftc_cli::robots::Ready::R7($x) => $to::R7($body),
        }
    };
}

pub(crate) use {dispatch, from_ready, run_types};
