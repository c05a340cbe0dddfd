//! Fixed-time settling-time bounds (SPEC section 6).
