//! URDF export: [`to_urdf`], so a model from a DH table or MJCF can be used
//! by ROS tools and checked by loading it back (tests/urdf.rs).

use std::fmt::Write as _;

use crate::model::{JointKind, Model};
use crate::spatial::Iso;
use crate::xml::escape;

fn xyz_rpy(x: &Iso) -> String {
    let t = x.trans;
    let r = x.rpy();
    format!("xyz=\"{:?} {:?} {:?}\" rpy=\"{:?} {:?} {:?}\"", t.x, t.y, t.z, r[0], r[1], r[2])
}

/// URDF text of a model. Loading it back gives the same M, bias, gravity
/// torque and end-effector pose; use
/// [`InertiaChecks::PsdOnly`](crate::InertiaChecks::PsdOnly) for DH tables
/// with rotor-like links.
///
/// It writes one URDF link per joint in its body frame (the frame right
/// after the joint's motion; for standard DH that is DH frame i-1 turned by
/// q_i, not DH frame i), joint offsets folded into the joint origins, the end
/// effector as the fixed child link `tool`, and the armature as
/// transmissions (rotor inertia = armature, gear ratio 1).
pub fn to_urdf(model: &Model) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(s, "<robot name=\"{}\" xmlns:drake=\"http://drake.mit.edu\">", escape(&model.name));
    let names: Vec<String> = model.joints.iter().map(|j| escape(&j.link)).collect();
    let base = unique("base", &names);
    let tool = unique("tool", &names);
    let _ = writeln!(s, "  <link name=\"{base}\"/>");
    let mut parent = base.clone();
    for (i, b) in model.bodies.iter().enumerate() {
        let info = &model.joints[i];
        let c = b.inertia.com();
        let ic = b.inertia.i_com();
        let _ = writeln!(s, "  <link name=\"{}\">", names[i]);
        let _ = writeln!(s, "    <inertial>\n      <origin xyz=\"{:?} {:?} {:?}\" rpy=\"0 0 0\"/>\n      <mass value=\"{:?}\"/>", c.x, c.y, c.z, b.inertia.m);
        let _ = writeln!(s, "      <inertia ixx=\"{:?}\" iyy=\"{:?}\" izz=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyz=\"{:?}\"/>\n    </inertial>\n  </link>", ic[(0, 0)], ic[(1, 1)], ic[(2, 2)], ic[(0, 1)], ic[(0, 2)], ic[(1, 2)]);
        let origin = b.pose_at_zero();
        let kind = match (b.kind, info.qlim) {
            (JointKind::Prismatic, _) => "prismatic",
            (JointKind::Revolute, Some(_)) => "revolute",
            (JointKind::Revolute, None) => "continuous",
        };
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"{kind}\">\n    <origin {}/>\n    <parent link=\"{parent}\"/>\n    <child link=\"{}\"/>\n    <axis xyz=\"0 0 1\"/>", escape(&info.name), xyz_rpy(&origin), names[i]);
        if let Some([lo, hi]) = info.qlim {
            let _ = writeln!(s, "    <limit lower=\"{lo:?}\" upper=\"{hi:?}\" effort=\"0\" velocity=\"0\"/>");
        }
        let _ = writeln!(s, "  </joint>");
        parent = names[i].clone();
    }
    let _ = writeln!(s, "  <link name=\"{tool}\"/>\n  <joint name=\"{tool}_fixed\" type=\"fixed\">\n    <origin {}/>\n    <parent link=\"{parent}\"/>\n    <child link=\"{tool}\"/>\n  </joint>", xyz_rpy(&model.ee));
    for (b, info) in model.bodies.iter().zip(&model.joints) {
        if b.armature != 0.0 {
            let j = escape(&info.name);
            let _ = writeln!(s, "  <transmission name=\"{j}_transmission\">\n    <type>transmission_interface/SimpleTransmission</type>\n    <joint name=\"{j}\"/>\n    <actuator name=\"{j}_motor\">\n      <drake:rotor_inertia value=\"{:?}\"/>\n      <drake:gear_ratio value=\"1\"/>\n    </actuator>\n  </transmission>", b.armature);
        }
    }
    let _ = writeln!(s, "</robot>");
    s
}

fn unique(base: &str, taken: &[String]) -> String {
    let mut n = base.to_string();
    while taken.contains(&n) {
        n.push('_');
    }
    n
}
