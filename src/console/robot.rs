//! Which robot the console's runs act on, chosen once when the server starts
//! (`redress serve --hal FILE`), and opening it for a run: the simulator in the
//! procedure's world, or the drivers of a real HAL configuration, opened only once the
//! preflight of `redress check` passed.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use bt_core::NodeInfo;
use hal::safety::BodyRegion;
use hal_drivers::config::{Backend, HalConfig};

use crate::catalog::Procedure;
use crate::console::error::ConsoleError;
use crate::preflight::{Checklist, Target, preflight};
use crate::run::World;

/// Which robot the console's runs act on.
#[derive(Clone, Debug)]
pub enum ConsoleRobot {
    /// The simulator, in each procedure's catalog world; the `backend: Sim` file that
    /// chose it, if one did.
    Simulator(Option<PathBuf>),
    /// The drivers of a `backend: Real` configuration.
    Real(Arc<RealRobot>),
}

impl Default for ConsoleRobot {
    fn default() -> Self {
        ConsoleRobot::Simulator(None)
    }
}

/// A real robot: its configuration, the file it came from, and whether a run holds it.
#[derive(Debug)]
pub struct RealRobot {
    /// The configuration, checked when the server started.
    pub config: HalConfig,
    /// The file it was read from.
    pub file: PathBuf,
    /// Set while a run holds the robot (see [`Claim`]).
    busy: AtomicBool,
}

/// A run's hold on the robot, released when dropped: two runs driving the same arms at
/// once would fight each other, so a real robot has one run at a time (the simulator
/// gives each run a world of its own).
#[derive(Debug)]
pub struct Claim(Option<Arc<RealRobot>>);

impl Drop for Claim {
    fn drop(&mut self) {
        if let Some(r) = &self.0 {
            r.busy.store(false, Ordering::Release);
        }
    }
}

impl ConsoleRobot {
    /// The robot `config` (read from `file`) names: the simulator for `backend: Sim`.
    pub fn new(config: HalConfig, file: &Path) -> Self {
        match config.backend {
            Backend::Sim => ConsoleRobot::Simulator(Some(file.to_path_buf())),
            Backend::Real => ConsoleRobot::Real(Arc::new(RealRobot {
                config,
                file: file.to_path_buf(),
                busy: AtomicBool::new(false),
            })),
        }
    }

    /// Whether runs move real arms.
    pub fn is_real(&self) -> bool {
        matches!(self, ConsoleRobot::Real(_))
    }

    /// In a few words, for every page's header: `Simulator`, `Real robot (lab.ron)`.
    pub fn label(&self) -> String {
        let named = self.named();
        let what = named.trim_start_matches("the ");
        let mut chars = what.chars();
        chars
            .next()
            .map_or(String::new(), |c| c.to_uppercase().chain(chars).collect())
    }

    /// In a sentence: `the simulator`, `the real robot (lab.ron)`.
    pub fn named(&self) -> String {
        match self.parts() {
            (what, None) => format!("the {what}"),
            (what, Some(f)) => format!("the {what} ({})", f.display()),
        }
    }

    /// What it is, and the file that chose it.
    fn parts(&self) -> (&'static str, Option<&Path>) {
        match self {
            ConsoleRobot::Simulator(f) => ("simulator", f.as_deref()),
            ConsoleRobot::Real(r) => ("real robot", Some(&r.file)),
        }
    }

    /// What a run of `procedure` acts on: the simulator in its world (with its ceiling)
    /// built now, or the real robot, to be opened on the run's thread since its
    /// preflight takes seconds.
    pub fn opening(&self, procedure: &Procedure) -> Result<Opening, ConsoleError> {
        Ok(match self {
            ConsoleRobot::Simulator(_) => Opening::Built(Box::new(simulated(procedure)?)),
            ConsoleRobot::Real(r) => Opening::Real(r.clone()),
        })
    }

    /// Hold the robot for one run; none while another run holds the real robot.
    pub fn claim(&self) -> Option<Claim> {
        match self {
            ConsoleRobot::Simulator(_) => Some(Claim(None)),
            ConsoleRobot::Real(r) => r
                .busy
                .compare_exchange(false, true, Ordering::AcqRel, Ordering::Acquire)
                .ok()
                .map(|_| Claim(Some(r.clone()))),
        }
    }
}

/// The simulator in the procedure's world, with its ceiling set.
fn simulated(p: &Procedure) -> Result<World, ConsoleError> {
    let mut world = World::simulated(
        p.world(None).map_err(crate::Error::from)?,
        Some(&p.scenario),
    )?;
    if let Some(c) = p.parameters.force_ceiling_n {
        world.set_ceiling(c)?;
    }
    Ok(world)
}

/// The world a run acts on, as far as it is had at Start.
pub enum Opening {
    /// The simulator, ready.
    Built(Box<World>),
    /// The real robot, opened on the run's thread once its preflight passed.
    Real(Arc<RealRobot>),
}

impl Opening {
    /// Whether it is the real robot.
    pub fn is_real(&self) -> bool {
        matches!(self, Opening::Real(_))
    }

    /// The body region the run's limits are for: the simulated anatomy's, or the site's.
    pub fn region(&self, procedure: &Procedure) -> BodyRegion {
        match self {
            Opening::Built(w) => w.region,
            Opening::Real(_) => procedure.site.region(),
        }
    }

    /// The world to run on (see [`RealRobot::open`] for the arguments), or in words why
    /// the robot was not started; `stop` set during the preflight closes the drivers
    /// again before anything moved.
    pub fn open(
        self,
        procedure: &Procedure,
        nodes: &[NodeInfo],
        name: &str,
        fragile: bool,
        stop: &AtomicBool,
    ) -> Result<World, String> {
        match self {
            Opening::Built(w) => Ok(*w),
            Opening::Real(r) => {
                let world = r.open(procedure, nodes, name, fragile)?;
                if stop.load(Ordering::Relaxed) {
                    return Err(
                        "The robot was not started: STOP was pressed during its check before moving."
                            .into(),
                    );
                }
                Ok(world)
            }
        }
    }
}

impl RealRobot {
    /// The drivers for a run of `procedure` (its tree `name` with `nodes`; `fragile` when
    /// its ceiling is the fragile-skin one), opened only once the preflight passed, with
    /// the procedure's ceiling set; or, in plain words, why the robot was not started.
    /// Takes a few seconds: the preflight watches every device's stream.
    pub fn open(
        &self,
        procedure: &Procedure,
        nodes: &[NodeInfo],
        name: &str,
        fragile: bool,
    ) -> Result<World, String> {
        let not_started = "The robot was not started";
        let region = procedure.site.region();
        let target = Target::tree(nodes, Some(procedure), name, None, region, fragile);
        let checklist = preflight(&self.config, &target).map_err(|e| {
            format!("{not_started}: its check before moving could not be made: {e}")
        })?;
        if !checklist.passed {
            return Err(refusal(&checklist));
        }
        let mut world = World::real(&self.config, &self.file, region)
            .map_err(|e| format!("{not_started}: it could not be opened: {e}"))?;
        if let Some(c) = procedure.parameters.force_ceiling_n {
            world
                .set_ceiling(c)
                .map_err(|e| format!("{not_started}: {e}"))?;
        }
        Ok(world)
    }
}

/// What a failed preflight found, in words: each failed check with its failed findings.
fn refusal(c: &Checklist) -> String {
    let failed: Vec<_> = c.items.iter().filter(|i| !i.passed).collect();
    let mut s = format!(
        "The robot was not started: it failed {} of {} checks before moving ({}).",
        failed.len(),
        c.items.len(),
        c.config
    );
    for item in failed {
        let found: Vec<&str> = item
            .lines
            .iter()
            .filter(|l| !l.passed)
            .map(|l| l.text.as_str())
            .collect();
        s.push_str(&format!(" Failed: {} — {}.", item.check, found.join("; ")));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preflight::{Item, Line};

    fn real() -> ConsoleRobot {
        let text =
            "HalConfig(backend: Real, hand: Some(Rh56Modbus(address: \"127.0.0.1:9\", id: 1)))";
        let config = HalConfig::parse("lab.ron", text).expect("a real configuration");
        ConsoleRobot::new(config, Path::new("lab.ron"))
    }

    #[test]
    fn a_real_robot_is_held_by_one_run_at_a_time_and_the_simulator_by_any() {
        let robot = real();
        assert!(robot.is_real());
        assert_eq!(robot.label(), "Real robot (lab.ron)");
        let first = robot.claim().expect("a free robot");
        assert!(robot.claim().is_none(), "held by the first run");
        drop(first);
        assert!(robot.claim().is_some(), "free again once the run ended");

        let sim = HalConfig::parse("sim.ron", "HalConfig(backend: Sim)").expect("a sim");
        let sim = ConsoleRobot::new(sim, Path::new("sim.ron"));
        assert!(!sim.is_real());
        assert_eq!(sim.label(), "Simulator (sim.ron)");
        let _a = sim.claim().expect("a world of its own");
        assert!(sim.claim().is_some());
        assert_eq!(ConsoleRobot::default().label(), "Simulator");
    }

    #[test]
    fn a_refusal_names_each_failed_check_with_what_it_found() {
        let c = Checklist::new(
            "lab.ron".into(),
            "the procedure leg".into(),
            vec![
                Item::new("force limits are set", vec![Line::pass("130 N")]),
                Item::new(
                    "the configured devices open and are healthy",
                    vec![
                        Line::pass("F/T: healthy"),
                        Line::fail("hand (127.0.0.1:9): did not open: refused"),
                    ],
                ),
            ],
        );
        assert_eq!(
            refusal(&c),
            "The robot was not started: it failed 1 of 2 checks before moving (lab.ron). \
             Failed: the configured devices open and are healthy — hand (127.0.0.1:9): did \
             not open: refused."
        );
    }
}
