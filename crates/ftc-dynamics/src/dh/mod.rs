//! Denavit–Hartenberg tables with link inertial parameters, in the Robotics
//! Toolbox's conventions.
//!
//! * Standard (distal) DH: link frame i = frame i-1 · Rz(θ_i) · Tz(d_i) ·
//!   Tx(a_i) · Rx(α_i); the joint variable is θ_i = q_i + offset_i (revolute)
//!   or d_i = q_i + offset_i (prismatic, then `d` must be 0 and `theta` is the
//!   constant angle).
//! * Modified (proximal, Craig) DH: link frame i = frame i-1 · Rx(α_{i-1}) ·
//!   Tx(a_{i-1}) · Rz(θ_i) · Tz(d_i); row i holds α_{i-1}, a_{i-1}, θ_i, d_i,
//!   as RTB's `RevoluteMDH` does.
//!
//! Per link (RTB names): `m` mass, `r` centre of mass in link frame i, `I`
//! inertia about the centre of mass in link frame i (3 values: diagonal; 6:
//! `[Ixx Iyy Izz Ixy Iyz Ixz]`; or a 3x3 matrix), `Jm` motor inertia and `G`
//! gear ratio (armature `Jm G²` is added to M's diagonal and `Jm G² qdd` to
//! tau, as RTB's `rne` does), `qlim`, `offset`.
//!
//! Friction (RTB's `B`, `Tc`) is not modelled.


mod read;
mod table;

pub use table::{DhConvention, DhLink, DhTable, InertiaSpec, Placement};
