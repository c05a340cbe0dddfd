//! Resolving a scenario's robot (built-in, DH, URDF or MJCF file, locks) into a model, and the
//! one dispatch per run on the model type and joint count.

use std::path::Path;

use ftc_core::robot::{Puma560Akb, RigidBodyArm, RobotModel};
use ftc_core::scenario::{engine_name, lock, PreparedRun, RunSpec, Scenario, ScenarioError, ROBOTS};
use ftc_dynamics::{DhTable, InertiaChecks, Loaded, Model, UrdfOptions};

/// A robot as the loop needs it.
pub enum Robot {
    /// The explicit closed form of the paper.
    Akb,
    Engine(Model),
}

/// Most joints a run can have (the dispatch instantiates the loop for 1..=MAX_DOF).
pub const MAX_DOF: usize = 7;

pub fn dh_file(path: &Path) -> Result<Model, String> {
    let text = crate::scenario_file::read_text(path, "DH table")?;
    let table: DhTable = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    Model::from_dh(&table).map_err(|e| format!("{}: {e}", path.display()))
}

fn checks(strict: bool) -> InertiaChecks {
    if strict {
        InertiaChecks::Strict
    } else {
        InertiaChecks::Lenient
    }
}

/// A URDF file with the loader's notes (`strict`: the physical checks of `--strict`).
pub fn urdf_file(path: &Path, tip: Option<&str>, strict: bool) -> Result<Loaded, String> {
    let text = crate::scenario_file::read_text(path, "URDF")?;
    let opts = UrdfOptions { tip_link: tip.map(str::to_string), checks: checks(strict), ..UrdfOptions::default() };
    Model::load_urdf_str(&text, &opts).map_err(|e| format!("{}: {e}", path.display()))
}

/// An MJCF file with the loader's notes (its messages already name file and line).
pub fn mjcf_file(path: &Path, strict: bool) -> Result<Loaded, String> {
    Model::load_mjcf_file(path, checks(strict)).map_err(|e| e.to_string())
}

/// Where a model comes from: exactly one of a built-in name, a DH, URDF or MJCF file.
#[derive(Clone, Copy, Debug, Default)]
pub struct Source<'a> {
    pub builtin: Option<&'a str>,
    pub dh: Option<&'a Path>,
    pub urdf: Option<&'a Path>,
    pub mjcf: Option<&'a Path>,
    /// Link ending a URDF chain.
    pub tip: Option<&'a str>,
    /// `--strict`: today's physical inertia checks instead of the lenient ones.
    pub strict: bool,
}

/// The source's robot with 1-based locks, and the loader's notes (for `--verbose`).
pub fn resolve(src: &Source, locks: &[(usize, f64)]) -> Result<(Robot, Vec<String>), String> {
    let loaded = match (src.builtin, src.dh, src.urdf, src.mjcf) {
        (Some("puma560-akb"), None, None, None) if locks.is_empty() => return Ok((Robot::Akb, vec![])),
        (Some("puma560-akb"), None, None, None) => return Err("the closed-form puma560-akb has only its 3 arm joints; lock wrist joints of puma560 or puma560-akb-links instead".into()),
        (Some(name), None, None, None) => {
            let engine = engine_name(name).ok_or_else(|| format!("unknown robot '{name}'; valid names: {}", ROBOTS.join(", ")))?;
            Loaded { model: ftc_dynamics::builtin(engine).ok_or_else(|| format!("robot '{name}' is missing from the engine"))?, notes: vec![] }
        }
        (None, Some(f), None, None) => Loaded { model: dh_file(f)?, notes: vec![] },
        (None, None, Some(f), None) => urdf_file(f, src.tip, src.strict)?,
        (None, None, None, Some(f)) => mjcf_file(f, src.strict)?,
        _ => return Err("give exactly one robot: a built-in name, a DH file, a URDF file or an MJCF file".into()),
    };
    let model = lock(&loaded.model, locks).map_err(|e| e.to_string())?;
    if model.dof() == 0 || model.dof() > MAX_DOF {
        return Err(format!("robot '{}' has {} joints after locking; runs support 1..={MAX_DOF}", model.name(), model.dof()));
    }
    Ok((Robot::Engine(model), loaded.notes))
}

/// The scenario's robot; file paths are relative to `base_dir` (the scenario file's folder).
pub fn of_scenario(s: &Scenario, base_dir: &Path) -> Result<Robot, String> {
    let r = &s.robot;
    let dh = r.dh.as_ref().map(|p| base_dir.join(p));
    let urdf = r.urdf.as_ref().map(|p| base_dir.join(p));
    let mjcf = r.mjcf.as_ref().map(|p| base_dir.join(p));
    let src = Source { builtin: r.builtin.as_deref(), dh: dh.as_deref(), urdf: urdf.as_deref(), mjcf: mjcf.as_deref(), tip: r.tip_link.as_deref(), strict: false };
    resolve(&src, &r.lock).map(|(robot, _)| robot)
}

/// Joints to lock, `[(joint 1-based, angle rad)]` (a newtype so clap takes it as one value).
#[derive(Clone, Debug, PartialEq)]
pub struct Locks(pub Vec<(usize, f64)>);

/// `--lock 4=0,5=0,6=0` (1-based joint = angle in rad).
pub fn parse_locks(s: &str) -> Result<Locks, String> {
    s.split(',')
        .filter(|p| !p.trim().is_empty())
        .map(|p| {
            let (j, v) = p.split_once('=').ok_or_else(|| format!("--lock '{p}': expected JOINT=ANGLE, e.g. 4=0"))?;
            let j: usize = j.trim().parse().map_err(|_| format!("--lock '{p}': joint must be a number >= 1"))?;
            let v: f64 = v.trim().parse().map_err(|_| format!("--lock '{p}': angle must be a number (rad)"))?;
            if j == 0 || !v.is_finite() {
                return Err(format!("--lock '{p}': joint numbers start at 1 and the angle must be finite"));
            }
            Ok((j, v))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Locks)
}

/// Makes a controller for whatever joint count the run was dispatched on.
pub trait ControllerFactory {
    fn make<const N: usize>(&self) -> Box<dyn ftc_core::control::Controller<N>>;
}

/// An operation on a built run of whatever type it was dispatched on (for fronts that hold a
/// run and call into it repeatedly: the Python online controller).
pub trait RunVisitor {
    type Output;
    fn visit<R: RobotModel<N>, const N: usize>(self, run: &mut PreparedRun<R, N>) -> Self::Output;
}

macro_rules! ready_enum {
    ($($n:literal => $v:ident),*) => {
        /// A run whose blocks are built: robot type and joint count fixed here, once per run.
        pub enum Ready {
            Akb(PreparedRun<Puma560Akb, 3>),
            $($v(PreparedRun<RigidBodyArm<$n>, $n>),)*
        }

        pub fn prepare(spec: &RunSpec, scenario: &Scenario, robot: &Robot) -> Result<Ready, ScenarioError> {
            match robot {
                Robot::Akb => Ok(Ready::Akb(scenario.build_with(spec, Puma560Akb::new())?)),
                Robot::Engine(m) => match m.dof() {
                    $($n => Ok(Ready::$v(scenario.build_with(spec, RigidBodyArm::<$n>::new(m).map_err(|e| ScenarioError::Combination(e.to_string()))?)?)),)*
                    n => Err(ScenarioError::Combination(format!("{n} joints: runs support 1..={MAX_DOF}"))),
                },
            }
        }

        impl Ready {
            /// Puts another controller in the loop of a built run (e.g. one written in Python);
            /// everything else (plant, observers, faults, recording) stays as built.
            pub fn replace_controller<F: ControllerFactory>(&mut self, make: &F) {
                struct Replace<'a, F>(&'a F);
                impl<F: ControllerFactory> RunVisitor for Replace<'_, F> {
                    type Output = ();
                    fn visit<R: RobotModel<N>, const N: usize>(self, run: &mut PreparedRun<R, N>) {
                        run.online.set_controller(self.0.make::<N>());
                    }
                }
                self.visit(Replace(make))
            }

            /// `v` applied to the run, monomorphised for its type.
            pub fn visit<V: RunVisitor>(&mut self, v: V) -> V::Output {
                match self {
                    Ready::Akb(p) => v.visit(p),
                    $(Ready::$v(p) => v.visit(p),)*
                }
            }
        }

        /// Simulates a prepared run of any type (the loop is monomorphised per type).
        pub fn simulate(spec: RunSpec, scenario: Scenario, ready: Ready) -> crate::runner::RunOutput {
            match ready {
                Ready::Akb(p) => crate::runner::finish(spec, scenario, p),
                $(Ready::$v(p) => crate::runner::finish(spec, scenario, p),)*
            }
        }

        /// The metrics of several prepared runs (`(index, spec, scenario, run)`), consecutive
        /// runs of one type in lockstep ([`crate::runner::lanes_with`]); `(index, metrics)`.
        pub fn metrics_lanes<'a>(runs: Vec<(usize, &'a RunSpec, &'a Scenario, Ready)>, prefix: Option<&crate::runner::SharedPrefix>) -> Vec<(usize, ftc_core::metrics::RunMetrics)> {
            let mut out = Vec::with_capacity(runs.len());
            let mut rest = runs.into_iter().peekable();
            while let Some((i, spec, scenario, ready)) = rest.next() {
                macro_rules! group {
                    ($variant:ident, $p:expr) => {{
                        let mut group = vec![(i, $p, spec, scenario)];
                        while matches!(rest.peek(), Some((_, _, _, Ready::$variant(_)))) {
                            if let Some((j, s, sc, Ready::$variant(q))) = rest.next() {
                                group.push((j, q, s, sc));
                            }
                        }
                        out.extend(crate::runner::lanes_with(group, prefix));
                    }};
                }
                match ready {
                    Ready::Akb(p) => group!(Akb, p),
                    $(Ready::$v(p) => group!($v, p),)*
                }
            }
            out
        }

        /// The first `samples` samples of a prepared run, to continue other runs from.
        pub fn prefix(scenario: &Scenario, ready: Ready, samples: usize) -> Option<Box<dyn std::any::Any + Send>> {
            match ready {
                Ready::Akb(p) => p.into_prefix(scenario, samples).map(|x| Box::new(x) as Box<dyn std::any::Any + Send>),
                $(Ready::$v(p) => p.into_prefix(scenario, samples).map(|x| Box::new(x) as Box<dyn std::any::Any + Send>),)*
            }
        }
    };
}

ready_enum!(1 => R1, 2 => R2, 3 => R3, 4 => R4, 5 => R5, 6 => R6, 7 => R7);
