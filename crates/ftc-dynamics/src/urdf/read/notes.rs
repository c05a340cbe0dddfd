//! Notes on the parts of a URDF file that play no part in the dynamics:
//! meshes (`package://` or file paths: visual and collision geometry only,
//! never opened) and elements outside URDF proper (`<gazebo>`,
//! `<drake:...>`, `<ros2_control>`, ...). `urdf-rs` skips them silently; the
//! CLI prints these notes with `--verbose` so a user sees what was not read.
//!
//! quick-xml rather than a DOM: extension elements often use a namespace
//! prefix the file never declares (`<drake:...>` without `xmlns:drake`),
//! which a namespace-checking parser refuses.

use std::collections::BTreeMap;

use quick_xml::events::Event;

/// Elements URDF defines, by parent element (`""` for the root's children).
fn known(parent: &str, name: &str) -> bool {
    match parent {
        "" => name == "robot",
        "robot" => matches!(name, "link" | "joint" | "material" | "transmission"),
        "link" => matches!(name, "inertial" | "visual" | "collision"),
        "inertial" => matches!(name, "origin" | "mass" | "inertia"),
        "visual" | "collision" => matches!(name, "origin" | "geometry" | "material"),
        "geometry" => matches!(name, "box" | "cylinder" | "sphere" | "mesh" | "capsule"),
        "material" => matches!(name, "color" | "texture"),
        "joint" => matches!(name, "origin" | "parent" | "child" | "axis" | "limit" | "calibration" | "dynamics" | "mimic" | "safety_controller"),
        // Transmissions are read for rotor inertia and gear ratio only; their
        // other contents are ROS control configuration.
        "transmission" => true,
        _ => false,
    }
}

/// One note per kind of ignored element and per mesh file.
pub(super) fn scan(xml: &str) -> Vec<String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<String> = vec![];
    // Unknown element path -> count; mesh file -> count.
    let mut unknown: BTreeMap<String, usize> = BTreeMap::new();
    let mut meshes: BTreeMap<String, usize> = BTreeMap::new();
    // Depth inside an unknown element (its contents are not looked at).
    let mut skip = 0usize;
    loop {
        let Ok(ev) = reader.read_event() else { break };
        match &ev {
            Event::Start(e) | Event::Empty(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                let empty = matches!(ev, Event::Empty(_));
                if skip > 0 {
                    skip += usize::from(!empty);
                    continue;
                }
                let parent = stack.last().map_or("", String::as_str);
                let in_transmission = stack.iter().any(|s| s == "transmission");
                if !in_transmission && !known(parent, &name) {
                    let path = if parent.is_empty() { format!("<{name}>") } else { format!("<{name}> in <{parent}>") };
                    *unknown.entry(path).or_default() += 1;
                    skip = usize::from(!empty);
                    continue;
                }
                if name == "mesh" {
                    if let Ok(Some(f)) = e.try_get_attribute("filename") {
                        *meshes.entry(String::from_utf8_lossy(&f.value).into_owned()).or_default() += 1;
                    }
                }
                if !empty {
                    stack.push(name);
                }
            }
            Event::End(_) => {
                if skip > 0 {
                    skip -= 1;
                } else {
                    stack.pop();
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let times = |n: usize| if n == 1 { String::new() } else { format!(" ({n} times)") };
    let mut notes: Vec<String> = unknown.into_iter().map(|(path, n)| format!("URDF: ignored {path}{}: not part of URDF's dynamics", times(n))).collect();
    notes.extend(meshes.into_iter().map(|(f, n)| format!("URDF: mesh '{f}'{} not opened: geometry plays no part in the dynamics", times(n))));
    notes
}
