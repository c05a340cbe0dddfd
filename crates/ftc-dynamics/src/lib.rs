//! Rigid-body dynamics of serial manipulators.
