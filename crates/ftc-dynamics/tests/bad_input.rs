//! Bad robot files never panic, and the fixtures they are made from are good:
//! every fixture loads as it is; cut short at many places, and with each
//! quoted value replaced by a bad one, it loads or returns an error, for
//! MJCF one that names the file and line it is about. What loads is exported
//! to MJCF, which must not panic either.
//!
//! MJCF fixtures are loaded from files in a scratch folder holding all of
//! them, so `<include>` resolves: a fragment (a file another fixture
//! includes) is loaded through the file that includes it. Fixtures named
//! `refused_*` are made to be refused and are left out here; the gripper is
//! read with its tip.


use std::path::{Path, PathBuf};

use ftc_dynamics::{to_mjcf, MjcfOptions, MjcfReadOptions, Model, UrdfOptions};

/// Every fixture (name, text), sorted; at least one of each kind.
fn fixtures() -> Vec<(String, String)> {
    let dir = crate::common::fixture("");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("fixtures folder {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf" || e == "xml") && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("refused_")))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let text = crate::common::fixture_text(&name);
            (name, text)
        })
        .collect();
    v.sort();
    assert!(v.iter().any(|(n, _)| n.ends_with(".urdf")) && v.iter().any(|(n, _)| n.ends_with(".xml")), "expected URDF and MJCF fixtures in {}: {:?}", dir.display(), v.iter().map(|f| &f.0).collect::<Vec<_>>());
    v
}

/// A scratch folder with a copy of every MJCF fixture.
fn mjcf_folder(test: &str, fixtures: &[(String, String)]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_input").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in fixtures.iter().filter(|(n, _)| n.ends_with(".xml")) {
        std::fs::write(dir.join(name), text).unwrap();
    }
    dir
}

/// The MJCF fixture to load for `name`: the one that includes it, or itself.
fn entry<'a>(name: &'a str, fixtures: &'a [(String, String)]) -> &'a str {
    fixtures.iter().find(|(n, t)| n != name && t.contains(&format!("file=\"{name}\""))).map_or(name, |(n, _)| n.as_str())
}

/// `message` begins `{dir}/{file}:{line}: ` for one of the MJCF fixtures.
fn names_file_and_line(message: &str, dir: &Path, fixtures: &[(String, String)]) -> bool {
    fixtures.iter().filter(|(n, _)| n.ends_with(".xml")).any(|(n, _)| {
        message.strip_prefix(&format!("{}:", dir.join(n).display())).and_then(|rest| rest.split_once(": ")).is_some_and(|(line, _)| !line.is_empty() && line.bytes().all(|b| b.is_ascii_digit()))
    })
}

/// Loads fixture `name` with its text replaced by `text` (MJCF: written into
/// `dir`, loaded through its entry, then put back); an MJCF error must name
/// file and line.
fn try_load(name: &str, text: &str, dir: &Path, fixtures: &[(String, String)]) -> Result<Model, String> {
    if name.ends_with(".urdf") {
        return Model::load_urdf_str(text, &UrdfOptions::default()).map(|l| l.model).map_err(|e| e.to_string());
    }
    std::fs::write(dir.join(name), text).unwrap();
    let tip = (name == "gripper.xml").then(|| "hand".to_string());
    let r = Model::load_mjcf_file_with(&dir.join(entry(name, fixtures)), &MjcfReadOptions { tip, ..Default::default() }).map(|l| l.model).map_err(|e| e.to_string());
    let original = &fixtures.iter().find(|(n, _)| n == name).unwrap().1;
    std::fs::write(dir.join(name), original).unwrap();
    if let Err(e) = &r {
        assert!(names_file_and_line(e, dir, fixtures), "{name}: the error does not begin with a fixture's path and line: {e}\n--- text:\n{text}");
    }
    r
}

/// [`try_load`], and what loads is exported to MJCF. Returns whether it loaded.
fn load(name: &str, text: &str, dir: &Path, fixtures: &[(String, String)]) -> bool {
    match try_load(name, text, dir, fixtures) {
        Ok(m) => {
            let _ = to_mjcf(&m, &MjcfOptions::default());
            true
        }
        Err(_) => false,
    }
}

#[test]
fn every_fixture_loads_as_it_is() {
    let all = fixtures();
    let dir = mjcf_folder("as_is", &all);
    for (name, text) in &all {
        if let Err(e) = try_load(name, text, &dir, &all) {
            panic!("fixture {name} does not load: {e}");
        }
    }
}

#[test]
fn truncated_files_are_errors_not_panics() {
    let all = fixtures();
    let dir = mjcf_folder("truncated", &all);
    for (name, text) in &all {
        let step = (text.len() / 150).max(1);
        let cuts: Vec<usize> = (0..text.len()).step_by(step).filter(|&c| text.is_char_boundary(c)).collect();
        let refused = cuts.iter().filter(|&&cut| !load(name, &text[..cut], &dir, &all)).count();
        // The empty text at least is refused: the loader did see the cuts.
        assert!(refused > 0, "{name}: none of {} truncations was refused", cuts.len());
        assert!(load(name, text, &dir, &all), "{name}: the whole text does not load (after its truncations were loaded)");
    }
}

#[test]
fn bad_numbers_are_errors_not_panics() {
    let all = fixtures();
    let dir = mjcf_folder("bad_numbers", &all);
    for (name, text) in &all {
        // Every quoted attribute value, one at a time.
        let quotes: Vec<usize> = text.match_indices('"').map(|(i, _)| i).collect();
        let mut refused = 0;
        for pair in quotes.chunks(2).filter(|p| p.len() == 2) {
            for bad in ["nan", "-1", "1e400", "", "0 0", "x"] {
                let mut t = text.clone();
                t.replace_range(pair[0] + 1..pair[1], bad);
                refused += usize::from(!load(name, &t, &dir, &all));
            }
        }
        assert!(refused > 0, "{name}: no bad value was refused");
    }
}
