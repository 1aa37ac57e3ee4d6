//! What the trees act on: the robot, which `redress run` builds from the simulator or
//! from real drivers.
//!
//! Trees are ticked against a [`Robot`] (`Box<dyn hal::Hal>`), so skills cannot know
//! which backend is behind it. The runner still wants to know what only the simulator
//! knows — the true force on the skin — and what the safety envelope did. Both are
//! behind the box once it is built, so [`Watched`] records them itself, every control
//! step, into a [`Telemetry`] that the runner reads through a shared handle.

use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

use hal::safety::{Safe, SafetyConfig, SafetyEvent, SafetyEventKind};
use hal::{Arm, ArmId, Camera, CameraId, Clock, ForceTorque, Hal, HalError, Hand, SurfaceScanner};
use sim_hal::{Anatomy, Scenario, Sim, SimError};

pub use skills::Robot;

/// What happened below the tree during a run, measured every control step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Telemetry {
    /// Control steps taken.
    pub steps: u64,
    /// Whether the backend knows the true force on the skin (the simulator does; a real
    /// robot only has its sensors).
    pub knows_skin_force: bool,
    /// Largest true force of the skin on either arm's tool, N (the simulator's contact model,
    /// not a sensor reading).
    pub peak_skin_force: f64,
    /// Backend time of that peak.
    pub peak_skin_force_at: Duration,
    /// Largest force magnitude the F/T sensor reported (with its noise), N.
    pub peak_ft_force: f64,
    /// Everything the safety envelope did, in order.
    pub safety_events: Vec<SafetyEvent>,
    /// The envelope's fault at the last step, if any.
    pub safety_fault: Option<String>,
}

/// A shared handle on a robot's [`Telemetry`]; clones share one record.
#[derive(Clone, Debug, Default)]
pub struct TelemetryHandle(Arc<Mutex<Telemetry>>);

impl TelemetryHandle {
    /// A copy of the record so far.
    pub fn snapshot(&self) -> Telemetry {
        self.lock().clone()
    }

    fn lock(&self) -> MutexGuard<'_, Telemetry> {
        // Only this module writes, and never panics while holding the lock; should a
        // poisoned lock still appear, the record it guards is as good as before.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// A backend the runner can watch: any HAL, and the true skin force if it knows it.
pub trait Backend: Hal + 'static {
    /// The true force on the skin now, N, when the backend knows it.
    fn true_skin_force(&self) -> Option<f64> {
        None
    }
}

impl Backend for Sim {
    fn true_skin_force(&self) -> Option<f64> {
        Some(self.peak_skin_force())
    }
}

impl Backend for hal::drivers::real::RealHal {}

/// A backend behind the safety envelope, recording [`Telemetry`] as it steps.
pub struct Watched<H: Backend> {
    safe: Safe<H>,
    telemetry: TelemetryHandle,
    /// Envelope events already copied into the telemetry.
    seen_events: usize,
}

/// The simulator behind the safety envelope.
pub type SimRobot = Watched<Sim>;

impl SimRobot {
    /// Build the world of a scenario, with the envelope set for the site's body region.
    pub fn new(scenario: Scenario) -> Result<Self, SimError> {
        let sim = Sim::new(scenario)?;
        let config = SafetyConfig::for_region(sim.anatomy().region);
        Ok(Watched::wrap(sim, config))
    }

    /// The patient's true anatomy (for tests and reports; skills never see it).
    pub fn anatomy(&self) -> &Anatomy {
        self.safe.inner().anatomy()
    }

    /// The scenario the world was built from.
    pub fn scenario(&self) -> &Scenario {
        self.safe.inner().scenario()
    }

    /// The simulator itself (for tests and evaluations that check the truth).
    pub fn sim(&self) -> &Sim {
        self.safe.inner()
    }
}

impl<H: Backend> Watched<H> {
    /// `inner` behind the envelope set by `config`.
    pub fn wrap(inner: H, config: SafetyConfig) -> Self {
        let mut robot = Watched {
            safe: Safe::new(inner, config),
            telemetry: TelemetryHandle::default(),
            seen_events: 0,
        };
        robot.record();
        robot
    }

    /// A handle that keeps reading the telemetry after the robot is boxed.
    pub fn telemetry(&self) -> TelemetryHandle {
        self.telemetry.clone()
    }

    /// Box it as the world trees are ticked with.
    pub fn into_robot(self) -> Robot {
        Box::new(self)
    }

    /// Fold the current state into the telemetry.
    fn record(&mut self) {
        let now = self.safe.clock().now();
        let skin = self.safe.inner().true_skin_force();
        let ft = self
            .safe
            .force_torque()
            .map(|ft| ft.wrench().value.force.norm())
            .unwrap_or(0.0);
        let events = self.safe.events();
        let mut t = self.telemetry.lock();
        t.knows_skin_force = skin.is_some();
        if let Some(skin) = skin
            && skin > t.peak_skin_force
        {
            t.peak_skin_force = skin;
            t.peak_skin_force_at = now;
        }
        if ft.is_finite() {
            t.peak_ft_force = t.peak_ft_force.max(ft);
        }
        t.safety_events
            .extend_from_slice(&events[self.seen_events.min(events.len())..]);
        self.seen_events = events.len();
        t.safety_fault = self.safe.safety_fault();
    }
}

impl<H: Backend> Hal for Watched<H> {
    fn arm(&mut self, id: ArmId) -> Result<&mut dyn Arm, HalError> {
        self.safe.arm(id)
    }
    fn hand(&mut self) -> Result<&mut dyn Hand, HalError> {
        self.safe.hand()
    }
    fn force_torque(&mut self) -> Result<&mut dyn ForceTorque, HalError> {
        self.safe.force_torque()
    }
    fn camera(&mut self, id: CameraId) -> Result<&mut dyn Camera, HalError> {
        self.safe.camera(id)
    }
    fn scanner(&mut self) -> Result<&mut dyn SurfaceScanner, HalError> {
        self.safe.scanner()
    }
    fn gripper(&mut self) -> Result<&mut dyn hal::Gripper, HalError> {
        self.safe.gripper()
    }
    fn tape_inspector(&mut self) -> Result<&mut dyn hal::TapeInspector, HalError> {
        self.safe.tape_inspector()
    }
    fn cutter(&mut self) -> Result<&mut dyn hal::Cutter, HalError> {
        self.safe.cutter()
    }
    fn clock(&self) -> &dyn Clock {
        self.safe.clock()
    }
    fn control_period(&self) -> Duration {
        self.safe.control_period()
    }
    fn control_step(&mut self) -> Result<(), HalError> {
        let stepped = self.safe.control_step();
        self.telemetry.lock().steps += 1;
        self.record();
        stepped
    }
    fn set_force_limit(&mut self, newtons: f64) -> Result<f64, HalError> {
        let set = self.safe.set_force_limit(newtons);
        self.record();
        set
    }
    fn safety_fault(&self) -> Option<String> {
        self.safe.safety_fault()
    }
}

/// One envelope event in words, e.g. `contact force 15.03 N above the 15.00 N limit`.
pub fn describe(kind: &SafetyEventKind) -> String {
    match kind {
        SafetyEventKind::ForceLimit { force, limit } => {
            format!("contact force {force:.2} N above the {limit:.2} N limit: motion stopped")
        }
        SafetyEventKind::StaleForceData { age, deadline } => format!(
            "force data {:.1} ms old (deadline {:.1} ms): motion stopped",
            age.as_secs_f64() * 1e3,
            deadline.as_secs_f64() * 1e3
        ),
        SafetyEventKind::SensorFault(why) => format!("force sensor fault: {why}: motion stopped"),
        SafetyEventKind::LimitSet(n) => format!("force limit set to {n:.1} N"),
        SafetyEventKind::Cleared => "fault cleared".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim_hal::Site;

    #[test]
    fn the_boxed_robot_keeps_reporting_through_the_handle() {
        let robot = SimRobot::new(Scenario::new(Site::LowerLeg, 0)).expect("the leg builds");
        let telemetry = robot.telemetry();
        let mut robot = robot.into_robot();
        for _ in 0..5 {
            robot.control_step().expect("a step");
        }
        assert_eq!(
            robot.set_force_limit(500.0),
            Ok(130.0),
            "capped by the lower leg"
        );
        let t = telemetry.snapshot();
        assert_eq!(t.steps, 5);
        assert_eq!(
            t.peak_skin_force, 0.0,
            "nothing touches the skin at the start"
        );
        assert!(
            t.peak_ft_force < 1.0,
            "only sensor noise: {}",
            t.peak_ft_force
        );
        assert_eq!(t.safety_events.len(), 1);
        assert_eq!(
            describe(&t.safety_events[0].kind),
            "force limit set to 130.0 N"
        );
        assert_eq!(t.safety_fault, None);
    }
}
