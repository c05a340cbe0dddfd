//! Motor inertia from `<transmission>` elements, which `urdf-rs` does not
//! model: read with quick-xml on the side (the elements, as Drake names
//! them, are listed on `Model::load_urdf_str`).

use std::collections::HashMap;

use crate::error::ModelError;

/// Rotor inertia and gear ratio per joint name, from `<transmission>` elements.
pub(super) fn armatures(xml: &str) -> Result<HashMap<String, f64>, ModelError> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = HashMap::new();
    let (mut inside, mut joint, mut rotor, mut gear) = (false, None::<String>, None::<f64>, None::<f64>);
    let mut in_reduction = false;
    let bad = |e: String| ModelError::UrdfParse(format!("in <transmission>: {e}"));
    let num = |s: &str, what: &str| s.trim().parse::<f64>().map_err(|_| ModelError::UrdfParse(format!("in <transmission>: {what} = '{s}' is not a number")));
    loop {
        let ev = reader.read_event().map_err(|e| ModelError::UrdfParse(e.to_string()))?;
        match &ev {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.name();
                let attr = |key: &str| -> Result<Option<String>, ModelError> {
                    match e.try_get_attribute(key).map_err(|x| bad(x.to_string()))? {
                        Some(a) => Ok(Some(a.unescape_value().map_err(|x| bad(x.to_string()))?.into_owned())),
                        None => Ok(None),
                    }
                };
                match name.as_ref() {
                    b"transmission" => {
                        inside = true;
                        (joint, rotor, gear) = (None, None, None);
                    }
                    b"joint" if inside => joint = attr("name")?,
                    b"drake:rotor_inertia" if inside => rotor = attr("value")?.map(|v| num(&v, "rotor_inertia")).transpose()?,
                    b"drake:gear_ratio" if inside => gear = attr("value")?.map(|v| num(&v, "gear_ratio")).transpose()?,
                    b"mechanicalReduction" if inside && matches!(ev, Event::Start(_)) => in_reduction = true,
                    _ => {}
                }
            }
            Event::Text(t) if in_reduction && gear.is_none() => {
                let s = t.decode().map_err(|x| bad(x.to_string()))?;
                gear = Some(num(&s, "mechanicalReduction")?);
            }
            Event::End(e) => match e.name().as_ref() {
                b"mechanicalReduction" => in_reduction = false,
                b"transmission" => {
                    inside = false;
                    if let (Some(j), Some(r)) = (joint.take(), rotor) {
                        let g = gear.unwrap_or(1.0);
                        if !(r.is_finite() && r >= 0.0 && g.is_finite()) {
                            return Err(ModelError::JointValue { joint: j, field: "rotor inertia, gear ratio", value: format!("{r}, {g}"), allowed: "rotor inertia must be finite and >= 0, gear ratio finite" });
                        }
                        out.insert(j, r * g * g);
                    }
                }
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}
