//! Text for the XML files the writers produce, shared so URDF and MJCF
//! escape names the same way.

/// `s` with the five characters XML reserves in attribute values replaced
/// (`'` needs no escape inside the double quotes used throughout).
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
