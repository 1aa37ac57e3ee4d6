//! The simulator: a fixed 1 kHz step over two arms, a hand, an F/T sensor, two cameras
//! and a scanner around one patient. Seeded and single-threaded: the same scenario gives
//! the same run, bit for bit.

use std::sync::Arc;
use std::time::Duration;

use hal::kinematics::Chain;
use hal::{
    Arm, ArmId, Camera, CameraId, Clock, ForceTorque, Hal, HalError, Hand, Pose, SurfaceMesh,
    SurfaceScanner, Vec3, Wrench,
};
use nalgebra::{Translation3, UnitQuaternion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::anatomy::{Anatomy, load_mesh};
use crate::clock::SimClock;
use crate::contact::{Tissue, sphere_contact_at};
use crate::devices::arm::SimArm;
use crate::devices::camera::{SimCamera, TapeRegion};
use crate::devices::cutter::SimCutter;
use crate::devices::force_torque::SimForceTorque;
use crate::devices::gripper::SimGripper;
use crate::devices::hand::{Grip, SimHand};
use crate::devices::inspector::SimInspector;
use crate::devices::scanner::SimScanner;
use crate::error::SimError;
use crate::faults::{self, FaultEvent};
use crate::scenario::{Fault, Scenario};
use crate::tape::feed::{GRIPPER, HAND};
use crate::tape::{
    ADHESION_STREAM, AdhesionField, CutPiece, Dressing, EdgeGeometry, End, NailContact, RollFeed,
    SimGauze, SimTape, Substrate, SubstrateKind, TapeEdge, TapeMaterial,
};

/// Control and physics period.
pub const PERIOD: Duration = Duration::from_millis(1);
/// Radius of the fingertip with its nail cap, m (RH56 fingertip pad ≈ 16 mm wide).
pub const FINGERTIP_RADIUS: f64 = 0.008;
/// Radius of the gripper's fingertip pads, m.
pub const GRIPPER_RADIUS: f64 = 0.010;
/// Flange to fingertip of the hand arm (F/T sensor 0.03 m + RH56 hand to index tip 0.15 m).
pub const HAND_TOOL: f64 = 0.18;
/// Flange to the gripper's pads (Franka Hand TCP, 0.1034 m).
pub const GRIPPER_TOOL: f64 = 0.1034;
/// Force the gripper holds a scenario's gauze pad with, N (a light grasp of a soft pad).
const GAUZE_GRASP: f64 = 10.0;
/// The F/T sensor sits this far behind the fingertip, along the tool z axis.
const SENSOR_BEHIND_TIP: f64 = 0.15;

pub use hal::kinematics::ready_pose;

fn along_z(d: f64) -> Pose {
    Pose::from_parts(Translation3::new(0.0, 0.0, d), UnitQuaternion::identity())
}

/// The simulated world.
pub struct Sim {
    scenario: Scenario,
    clock: SimClock,
    anatomy: Anatomy,
    skin: Arc<SurfaceMesh>,
    tissue: Tissue,
    hand_arm: SimArm,
    gripper_arm: SimArm,
    hand: SimHand,
    gripper: SimGripper,
    inspector: SimInspector,
    ft: SimForceTorque,
    wrist: SimCamera,
    scene: SimCamera,
    scanner: SimScanner,
    rng: ChaCha8Rng,
    force_noise: Normal<f64>,
    torque_noise: Normal<f64>,
    hand_contact: Option<crate::contact::Contact>,
    /// Net pull of the held strip's spans on the skin at the last step, N.
    tape_load: f64,
    /// The roll's dispenser: its tape and blade (a roll scenario only).
    cutter: Option<SimCutter>,
    /// Whether the gripper was closed at the last step.
    gripper_was_closed: bool,
    /// The dispenser's roll beside the skin (`Scenario::dispenser`): its surface and the
    /// mechanics of contacts with it.
    roll_surface: Option<(Arc<SurfaceMesh>, Tissue)>,
    /// Whether the fingertip's contact at the last step was with the dispenser's roll.
    hand_on_roll: bool,
    /// Whether the gripper's contact at the last step was with the dispenser's roll.
    gripper_on_roll: bool,
    /// Per tool (fingertip, gripper) and surface (skin, roll): where the tool was at its
    /// last closest-point query and its signed distance then (see [`Sim::touch`]).
    clearance: [[Option<(Vec3, f64)>; 2]; 2],
    /// Every injected fault's first effect (`faults.rs`).
    fault_log: Vec<FaultEvent>,
    /// Grasps of tape the hand has taken, and when an injected slip takes the latest out.
    hand_grasps: u32,
    slip_at: Option<(Duration, usize)>,
    /// Whether an injected tear has parted the old dressing.
    torn: bool,
}

impl Sim {
    /// Build the world of a scenario.
    pub fn new(scenario: Scenario) -> Result<Self, SimError> {
        scenario
            .check_roll()
            .map_err(|(_, message)| SimError::Scenario {
                path: "scenario".into(),
                line: 1,
                column: 1,
                message,
            })?;
        let mut anatomy = scenario.site.anatomy(scenario.resolution);
        if let Some(path) = &scenario.mesh {
            anatomy.mesh = load_mesh(path)?;
            anatomy.wound = anatomy.mesh.closest(&anatomy.wound).point;
        }
        // A roll stands on the table under the site's wound and replaces the skin; its
        // outer layer is the one strip, and the middle of its free end the new wound point.
        let roll = match scenario.roll {
            Some(roll) => {
                let arc = roll.arc(anatomy.wound);
                anatomy.mesh =
                    roll.mesh(anatomy.wound, scenario.resolution)
                        .map_err(|e| SimError::Mesh {
                            path: format!("tape roll {roll:?}"),
                            message: e.to_string(),
                        })?;
                anatomy.wound = arc.point(0.0, 0.0);
                Some((roll, arc))
            }
            None => None,
        };
        let skin = Arc::new(anatomy.mesh.clone());
        // A dispenser beside the patient: its roll is a second surface, which the cameras
        // see with the skin (the scanner sees the patient alone).
        let dispenser = match scenario.dispenser {
            Some(d) => Some(dispenser_roll(&d, &anatomy, scenario.resolution)?),
            None => None,
        };
        let view = match &dispenser {
            Some((_, _, mesh)) => Arc::new(merge(&skin, mesh)?),
            None => skin.clone(),
        };
        let kind = scenario.substrate_kind();
        let substrate = Substrate::of(kind);
        let mut tissue = scenario.tissue;
        if kind != SubstrateKind::Skin {
            tissue.youngs_modulus_kpa = substrate.youngs_modulus_kpa;
            tissue.friction = substrate.friction;
        }
        let chain = Chain::panda().map_err(|e| SimError::Kinematics(e.to_string()))?;
        let q = ready_pose();
        let hand_base = Pose::from_parts(
            Translation3::new(0.0, -0.35, 0.0),
            UnitQuaternion::identity(),
        );
        let gripper_base = Pose::from_parts(
            Translation3::new(0.0, 0.35, 0.0),
            UnitQuaternion::identity(),
        );
        let hand_chain = chain.clone().with_tool(along_z(HAND_TOOL));
        let gripper_chain = chain.with_tool(along_z(GRIPPER_TOOL));
        // With a strip to place, each arm starts holding one end 10 cm above the wound,
        // pads facing down, the strip slack along y between them.
        let (qh, qg) = match &scenario.held_tape {
            None => (q, q),
            Some(t) => {
                let half = 0.45 * t.length_mm * 1e-3;
                let above = anatomy.wound + Vec3::new(0.0, 0.0, 0.1);
                // Tool x points outward along the strip, as a placement plan holds it.
                let at = |chain: &Chain, base: &Pose, y: f64, pad: f64| {
                    let x = Vec3::y() * y.signum();
                    let z = -Vec3::z();
                    let r = nalgebra::Rotation3::from_basis_unchecked(&[x, z.cross(&x), z]);
                    let tool = Pose::from_parts(
                        (above + Vec3::new(0.0, y, pad)).into(),
                        UnitQuaternion::from_rotation_matrix(&r),
                    );
                    hal::kinematics::solve(chain, &q, &(base.inverse() * tool), &Default::default())
                        .map(|s| s.q)
                        .map_err(|e| SimError::Kinematics(format!("holding the tape: {e}")))
                };
                (
                    at(&hand_chain, &hand_base, -half, FINGERTIP_RADIUS)?,
                    at(&gripper_chain, &gripper_base, half, GRIPPER_RADIUS)?,
                )
            }
        };
        let mut hand_arm = SimArm::new(hand_chain, hand_base, qh);
        let mut gripper_arm = SimArm::new(gripper_chain, gripper_base, qg);
        hand_arm.pad = FINGERTIP_RADIUS;
        gripper_arm.pad = GRIPPER_RADIUS;
        let wrist = SimCamera::new(view.clone(), wrist_camera(&hand_arm.tool()));
        // Scene camera 0.8 m above the wound, looking straight down (optical z = world −z).
        let down = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
        let scene_pose = Pose::from_parts((anatomy.wound + Vec3::new(0.0, 0.0, 0.8)).into(), down);
        let mut scene = SimCamera::new(view, scene_pose);
        let mut strips: Vec<TapeRegion> = match roll {
            Some((roll, arc)) => vec![TapeRegion::Arc {
                arc,
                length: roll.free_arc_mm * 1e-3,
                half_width: 0.5 * roll.width(),
            }],
            None => scenario
                .tapes
                .iter()
                .map(|t| {
                    let a = t.angle_deg.to_radians();
                    TapeRegion::Flat {
                        center: anatomy.wound + Vec3::new(t.along_mm, t.across_mm, 0.0) * 1e-3,
                        dir: Vec3::new(a.cos(), a.sin(), 0.0),
                        half_length: t.length_mm * 0.5e-3,
                        half_width: t.width_mm * 0.5e-3,
                    }
                })
                .collect(),
        };
        if let Some((d, arc, _)) = &dispenser {
            strips.push(TapeRegion::Arc {
                arc: *arc,
                length: d.roll.free_arc_mm * 1e-3,
                half_width: 0.5 * d.roll.width(),
            });
        }
        scene.tapes = strips.clone();
        let mut wrist = wrist;
        wrist.tapes = strips;
        let noise = scenario.noise;
        let bad = |what: &str, e: rand_distr::NormalError| SimError::Scenario {
            path: "scenario".into(),
            line: 1,
            column: 1,
            message: format!("{what}: {e}"),
        };
        let mut sim = Sim {
            clock: SimClock::default(),
            skin: skin.clone(),
            tissue,
            hand_arm,
            gripper_arm,
            hand: SimHand::new(),
            gripper: SimGripper::default(),
            inspector: SimInspector::default(),
            ft: SimForceTorque::new(),
            wrist,
            scene,
            // Independent streams: the scanner's draws do not shift the sensor noise.
            scanner: SimScanner::new(skin, noise.scan_mm * 1e-3, scenario.seed ^ 0x5CA4),
            rng: ChaCha8Rng::seed_from_u64(scenario.seed),
            force_noise: Normal::new(0.0, noise.ft_force_n)
                .map_err(|e| bad("noise.ft_force_n", e))?,
            torque_noise: Normal::new(0.0, noise.ft_torque_nm)
                .map_err(|e| bad("noise.ft_torque_nm", e))?,
            hand_contact: None,
            tape_load: 0.0,
            cutter: None,
            gripper_was_closed: false,
            roll_surface: None,
            hand_on_roll: false,
            gripper_on_roll: false,
            clearance: [[None; 2]; 2],
            fault_log: Vec::new(),
            hand_grasps: 0,
            slip_at: None,
            torn: false,
            anatomy,
            scenario,
        };
        // The first strip's end along its direction is the free end a nail can lift (on
        // a roll, the outer layer's, which runs half a turn before s wraps); its adhesion
        // varies along it from its own random stream.
        let seed = sim.scenario.seed ^ ADHESION_STREAM;
        let edge = match (roll, sim.wrist.tapes.first().copied()) {
            (Some((roll, arc)), _) => {
                let geometry = EdgeGeometry::Arc(arc);
                Some((geometry, 0.5 * roll.width(), geometry.reach()))
            }
            (
                None,
                Some(TapeRegion::Flat {
                    center,
                    dir,
                    half_length,
                    half_width,
                }),
            ) => {
                let tip = sim.skin.closest(&(center + dir * half_length));
                let inward = (-dir - tip.normal * (-dir).dot(&tip.normal)).normalize();
                let geometry = EdgeGeometry::Flat {
                    end: tip.point,
                    inward,
                    normal: tip.normal,
                };
                Some((geometry, half_width, 2.0 * half_length))
            }
            (None, _) => None,
        };
        sim.inspector.edge = edge.map(|(geometry, half_width, length)| {
            let adhesion = AdhesionField::seeded(substrate.adhesion_energy, length, seed);
            let edge = TapeEdge::new(geometry, half_width, length, substrate, adhesion);
            // A gauze under the strip (`Scenario::gauze`, checked to lie under it).
            match (sim.scenario.gauze, sim.scenario.tapes.first()) {
                (Some(g), Some(t)) if roll.is_none() => {
                    let (from, to) = g.span_mm(t.length_mm);
                    edge.with_gauze(from * 1e-3, to * 1e-3)
                }
                _ => edge,
            }
        });
        // A strip on the skin (not a roll's outer layer) is a dressing the hand can peel
        // off by its lifted end, its tape Micropore's E·h (`tape/dressing.rs`).
        if roll.is_none()
            && let Some(e) = &sim.inspector.edge
        {
            let m = TapeMaterial::default();
            sim.inspector.dressing =
                Some(Dressing::new(2.0 * e.half_width(), m.membrane_stiffness()));
        }
        // A roll stands in a dispenser: its tape comes off by the lifted end and its
        // blade cuts it (`tape/feed.rs`, `devices/cutter.rs`), Micropore's E·h.
        if let Some((roll, arc)) = roll {
            let eh = TapeMaterial::default().membrane_stiffness();
            let material = TapeMaterial {
                width: roll.width(),
                axial_stiffness: eh * roll.width(),
                ..TapeMaterial::default()
            };
            let feed = RollFeed::new(arc, roll.width(), eh, substrate.adhesion_energy);
            sim.cutter = Some(SimCutter::new(roll.blade(arc.axis_point), feed, material));
        }
        // The dispenser's roll: its own end to lift (its adhesion from a stream of its own),
        // its tape to unwind and its blade, like a roll scenario's.
        if let Some((d, arc, mesh)) = dispenser {
            let roll_substrate = Substrate::of(SubstrateKind::Roll);
            let geometry = EdgeGeometry::Arc(arc);
            let length = geometry.reach();
            let adhesion = AdhesionField::seeded(
                roll_substrate.adhesion_energy,
                length,
                seed ^ DISPENSER_STREAM,
            );
            sim.inspector.roll_edge = Some(TapeEdge::new(
                geometry,
                0.5 * d.roll.width(),
                length,
                roll_substrate,
                adhesion,
            ));
            let eh = TapeMaterial::default().membrane_stiffness();
            let material = TapeMaterial {
                width: d.roll.width(),
                axial_stiffness: eh * d.roll.width(),
                ..TapeMaterial::default()
            };
            let feed = RollFeed::new(arc, d.roll.width(), eh, roll_substrate.adhesion_energy);
            sim.cutter = Some(SimCutter::new(d.roll.blade(arc.axis_point), feed, material));
            let mut roll_tissue = sim.scenario.tissue;
            roll_tissue.youngs_modulus_kpa = roll_substrate.youngs_modulus_kpa;
            roll_tissue.friction = roll_substrate.friction;
            sim.roll_surface = Some((Arc::new(mesh), roll_tissue));
        }
        // A gauze pad in the closed gripper, to let go onto the wound (`tape/gauze.rs`).
        if let Some(g) = sim.scenario.held_gauze {
            sim.gripper.closed = true;
            sim.gripper.force = GAUZE_GRASP;
            sim.gripper_was_closed = true;
            sim.inspector.gauze = Some(SimGauze::new(g.size_mm * 1e-3));
        }
        if let Some(t) = sim.scenario.held_tape {
            sim.hand.pinch();
            sim.gripper.closed = true;
            sim.gripper.holds_strip = true;
            let material = TapeMaterial {
                width: t.width_mm * 1e-3,
                ..TapeMaterial::default()
            };
            let [a, b] = sim.grips();
            let tape = SimTape::new(material, t.length_mm * 1e-3, a, b);
            sim.inspector.tapes.push(tape);
            sim.inspector.peak.push(0.0);
        }
        sim.sense();
        Ok(sim)
    }

    /// The patient's anatomy (true surface).
    pub fn anatomy(&self) -> &Anatomy {
        &self.anatomy
    }

    /// The scenario this world was built from.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// True force of the skin on the fingertip, N (world frame): what the skin feels (zero
    /// while the fingertip presses the dispenser's roll instead).
    pub fn skin_force(&self) -> Vec3 {
        if self.hand_on_roll {
            return Vec3::zeros();
        }
        self.tip_contact_force()
    }

    /// Force of whatever the fingertip touches on it, N (world frame): the skin's, or the
    /// dispenser roll's.
    fn tip_contact_force(&self) -> Vec3 {
        let v = self.hand_arm.state().tool_velocity;
        self.hand_contact
            .map(|c| c.force(&v))
            .unwrap_or_else(Vec3::zeros)
    }

    /// Largest true force on the skin now, N: of either arm's tool, of a held strip's
    /// tension pulling it onto the skin, or of a peeled dressing's front pulling it out,
    /// whichever is largest.
    pub fn peak_skin_force(&self) -> f64 {
        let gripper = if self.gripper_on_roll {
            0.0
        } else {
            self.gripper_arm.contact_force.norm()
        };
        self.skin_force()
            .norm()
            .max(gripper)
            .max(self.tape_load)
            .max(self.peel_skin_load())
    }

    /// The dressing the hand peels off by its lifted end (the first strip on the skin), with
    /// its flap's state; `None` without one (no strip, or a roll). For evaluations.
    pub fn dressing(&self) -> Option<&Dressing> {
        self.inspector.dressing.as_ref()
    }

    /// Whether the hand's pinch holds the dressing's lifted flap.
    pub fn flap_held(&self) -> bool {
        self.hand.holds_flap()
    }

    /// Tension of the held flap at the last step, N (0 when nothing is held or pulls).
    pub fn peel_tension(&self) -> f64 {
        self.dressing().map_or(0.0, |d| d.tension())
    }

    /// The peel front's pull on the skin along its normal at the last step, N.
    pub fn peel_skin_load(&self) -> f64 {
        self.dressing().map_or(0.0, |d| d.skin_load())
    }

    /// The peel angle at the last step, rad (180° back over the tape, 90° straight up);
    /// `None` when the flap does not pull (not held, slack, or the tape off the skin).
    pub fn peel_angle(&self) -> Option<f64> {
        self.dressing().and_then(|d| d.angle())
    }

    /// The pinch point the hand grasps with: the index pad, world frame.
    pub fn pinch_point(&self) -> Vec3 {
        self.hand.pinch_point(self.hand_arm.pad)
    }

    /// How far the first strip's free end is lifted from the skin, m (the paper's effective
    /// removal length); `None` without strips on the skin.
    pub fn lifted_length(&self) -> Option<f64> {
        self.inspector.edge.as_ref().map(|e| e.lifted())
    }

    /// The tape end a nail can lift (the first strip's, or a roll's outer layer's), with
    /// its true geometry; `None` without one. For evaluations: skills never see it.
    pub fn tape_edge(&self) -> Option<&TapeEdge> {
        self.inspector.edge.as_ref()
    }

    /// The dispenser roll's end (`Scenario::dispenser`), with its true geometry; `None`
    /// without a dispenser. For evaluations.
    pub fn dispenser_edge(&self) -> Option<&TapeEdge> {
        self.inspector.roll_edge.as_ref()
    }

    /// The roll's tape coming off it (unwinding, holders, cuts); `None` without a roll.
    /// For evaluations: skills see only the arms' forces and the F/T sensor.
    pub fn roll_feed(&self) -> Option<&RollFeed> {
        self.cutter.as_ref().map(|c| &c.feed)
    }

    /// Tape off the roll, from its free end to where it leaves the roll, m; `None` without
    /// a roll. It starts at the nail's lifted length once the tape is grasped, grows as
    /// the roll unwinds, and a cut leaves what hangs from the roll to the cut.
    pub fn unwound_length(&self) -> Option<f64> {
        self.roll_feed().map(|f| f.unwound())
    }

    /// Tension of the span from the roll to its innermost holder at the last step, N (0
    /// when slack or not held).
    pub fn unwind_tension(&self) -> f64 {
        self.roll_feed().map_or(0.0, |f| f.tension())
    }

    /// Whether the gripper holds tape: the roll's span, or a fresh strip's end.
    pub fn gripper_holds_tape(&self) -> bool {
        self.gripper.closed
            && (self.gripper.holds_strip
                || self
                    .roll_feed()
                    .is_some_and(|f| f.held_at(GRIPPER).is_some()))
    }

    /// The dispenser blade's point, world frame; `None` without a roll.
    pub fn blade(&self) -> Option<Vec3> {
        self.cutter.as_ref().map(|c| c.blade)
    }

    /// The piece the last cut took off the roll (its true lengths, m); `None` before a cut.
    pub fn cut_piece(&self) -> Option<CutPiece> {
        self.cutter.as_ref().and_then(|c| c.last_cut())
    }

    /// The gauze pad the gripper held (`Scenario::held_gauze`): its size and, once let go,
    /// where its grid points lie; `None` without one. For evaluations.
    pub fn gauze(&self) -> Option<&SimGauze> {
        self.inspector.gauze.as_ref()
    }

    /// The strips of fresh tape in the world, oldest first (placed, or still held): each
    /// element's position and adhesion state. For recordings and evaluations.
    pub fn tapes(&self) -> &[SimTape] {
        &self.inspector.tapes
    }

    /// Every number that describes the world's state, for determinism checks.
    pub fn snapshot(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for arm in [&self.hand_arm, &self.gripper_arm] {
            out.extend(arm.joints().iter());
            out.extend(arm.tool().to_homogeneous().iter());
            out.extend(arm.contact_force.iter());
        }
        let w = self.ft.wrench().value;
        out.extend(w.force.iter().chain(w.torque.iter()));
        for tape in &self.inspector.tapes {
            out.extend(tape.positions().iter().flat_map(|p| p.iter().copied()));
        }
        out.extend(self.lifted_length());
        out.extend(self.dispenser_edge().map(|e| e.lifted()));
        out.push(self.peel_tension());
        out.extend(self.unwound_length());
        out.push(self.unwind_tension());
        out.push(self.clock.now().as_secs_f64());
        out
    }

    /// Where each arm's pad holds a tape end: the pad surface, along the tool's z.
    fn grips(&self) -> [Vec3; 2] {
        [&self.hand_arm, &self.gripper_arm].map(|arm| {
            let t = arm.tool();
            t.translation.vector + t.rotation * Vec3::z() * arm.pad
        })
    }

    /// The tape model's step: the held strip follows the grips, tools press what lies
    /// under them, the nail lifts the first strip's end, the pinch grasps or lets go of
    /// that end's flap and a held flap peels the dressing, and the pulls go to the arms
    /// for their next step.
    fn step_tape(&mut self) {
        self.take_cut_strip();
        self.drop_gauze();
        self.slip_if_due();
        let held_before = self.hand.holds_flap();
        let grips = self.grips();
        let held = [
            self.hand.holds_strip().then_some(grips[0]),
            (self.gripper.closed && self.gripper.holds_strip).then_some(grips[1]),
        ];
        let contacts = [
            self.hand_arm
                .contact
                .map(|c| (c, self.hand_arm.contact_force.norm(), FINGERTIP_RADIUS)),
            self.gripper_arm
                .contact
                .map(|c| (c, self.gripper_arm.contact_force.norm(), GRIPPER_RADIUS)),
        ];
        let mut pulls = [Vec3::zeros(); 2];
        let mut stiff = [nalgebra::Matrix3::zeros(); 2];
        let last = self.inspector.tapes.len().checked_sub(1);
        for (i, tape) in self.inspector.tapes.iter_mut().enumerate() {
            // Only the newest strip can still be held.
            if Some(i) == last {
                pulls = tape.step(&self.skin, held);
                stiff = [tape.stiffness(End::Start), tape.stiffness(End::End)];
            }
            let mut tools = 0.0;
            for (c, force, radius) in contacts.iter().flatten() {
                // Contact patch of a sphere pressed δ deep: a = √(r·δ) (Hertz).
                let patch = (radius * c.depth.max(0.0)).sqrt();
                tape.press(&self.skin, &c.point, &c.normal, *force, patch);
                tools += force;
            }
            let load = if Some(i) == last {
                (pulls[0] + pulls[1]).norm()
            } else {
                0.0
            };
            if Some(i) == last {
                self.tape_load = load;
            }
            self.inspector.peak[i] = self.inspector.peak[i].max(load + tools);
        }
        // The pinch closing on the dressing's flap, or opening (see tape/dressing.rs).
        self.grasp_flap();
        // The nail under a tape edge feels the peel front (see tape/edge.rs); an index
        // finger pinching the flap is no nail under the tape.
        let nail = self
            .hand_contact
            .filter(|_| !self.hand.holds_flap())
            .map(|c| NailContact {
                point: c.point,
                normal_force: c.spring.norm(),
                velocity: self.hand_arm.state().tool_velocity,
            });
        // The nail works on the end of the surface it touches: the dispenser's roll, or
        // the skin (which is the roll itself in a roll scenario).
        if nail.is_some() {
            self.inspector.nail_on_roll = self.hand_on_roll;
        }
        let on_roll = self.hand_on_roll;
        let mut damping = nalgebra::Matrix3::zeros();
        for (edge, touched) in [
            (self.inspector.edge.as_mut(), !on_roll),
            (self.inspector.roll_edge.as_mut(), on_roll),
        ] {
            if let Some(e) = edge {
                e.step(nail.filter(|_| touched));
                damping += e.damping();
            }
        }
        // Its resistance goes to the arm as damping, integrated implicitly.
        self.hand_arm.peel_damping = damping;
        // The held flap pulls the hand like a held strip's span: force and stiffness.
        let (flap, flap_stiffness) = self.peel_dressing();
        // The roll's tape pulls whichever of the hand and the gripper hold it.
        let (feed, feed_stiffness) = self.feed_roll();
        if !held_before && self.hand.holds_flap() {
            self.grasped();
        }
        self.hand_arm.tape_force = pulls[0] + flap + feed[0];
        self.gripper_arm.tape_force = pulls[1] + feed[1];
        self.hand_arm.tape_stiffness = stiff[0] + flap_stiffness + feed_stiffness[0];
        self.gripper_arm.tape_stiffness = stiff[1] + feed_stiffness[1];
    }

    /// The hand took hold of tape (a dressing's flap or the roll's): an injected slip of
    /// this grasp is set to come.
    fn grasped(&mut self) {
        self.hand_grasps += 1;
        let now = self.clock.now();
        for (i, f) in self.scenario.faults.iter().enumerate() {
            if let Fault::GraspSlip { grasp, after_s } = *f
                && grasp == self.hand_grasps
            {
                self.slip_at = Some((now + Duration::from_secs_f64(after_s), i));
            }
        }
    }

    /// An injected slip whose time has come: the tape comes out of the pinch.
    fn slip_if_due(&mut self) {
        let now = self.clock.now();
        let Some((at, fault)) = self.slip_at.filter(|(at, _)| now >= *at) else {
            return;
        };
        self.slip_at = None;
        if self.hand.holds_flap() {
            self.hand.grip = Grip::Empty;
            if let Some(c) = &mut self.cutter {
                c.feed.release(HAND);
            }
            self.log_fault(fault, at.as_secs_f64());
        }
    }

    /// The first effect of fault `fault`, at `time` s.
    fn log_fault(&mut self, fault: usize, time: f64) {
        if self.fault_log.iter().any(|e| e.fault == fault) {
            return;
        }
        let name = self.scenario.faults.get(fault).map_or("?", |f| f.name());
        self.fault_log.push(FaultEvent { time, fault, name });
    }

    /// Every injected fault's first effect so far, in order.
    pub fn fault_log(&self) -> &[FaultEvent] {
        &self.fault_log
    }

    /// The gripper opening lets the gauze pad go where its pads are (`tape/gauze.rs`).
    fn drop_gauze(&mut self) {
        if self.gripper.closed {
            return;
        }
        let pads = self.grips()[1];
        let frame = self.gripper_arm.tool();
        if let Some(g) = self.inspector.gauze.as_mut().filter(|g| !g.released()) {
            g.release(&self.skin, &pads, &frame, &self.anatomy.wound);
        }
    }

    /// A strip the cutter made at the last cut becomes the newest held strip, the hand
    /// holding its start and the gripper its end, as a placement scenario's.
    fn take_cut_strip(&mut self) {
        let Some((tape, held)) = self.cutter.as_mut().and_then(|c| c.fresh.take()) else {
            return;
        };
        if held[0] && self.hand.closed() {
            self.hand.grip = Grip::Strip;
        } else if self.hand.grip == Grip::Flap {
            self.hand.grip = Grip::Empty;
        }
        self.gripper.holds_strip = held[1] && self.gripper.closed;
        self.inspector.tapes.push(tape);
        self.inspector.peak.push(0.0);
    }

    /// The roll's tape: the pinch and the gripper grasp it as they close near it (a miss
    /// elsewhere), the roll unwinds under their pull, a pull above what one holds slips
    /// it out. Returns the pull on each arm's tool (hand, gripper) and its stiffness.
    fn feed_roll(&mut self) -> ([Vec3; 2], [nalgebra::Matrix3<f64>; 2]) {
        let zero = ([Vec3::zeros(); 2], [nalgebra::Matrix3::zeros(); 2]);
        let gripper_closed = self.gripper.closed;
        let gripper_just_closed = gripper_closed && !self.gripper_was_closed;
        self.gripper_was_closed = gripper_closed;
        // The dispenser's roll end, or in a roll scenario the one end there is.
        let edge = self
            .inspector
            .roll_edge
            .as_ref()
            .or(self.inspector.edge.as_ref());
        let (Some(cutter), Some(edge)) = (&mut self.cutter, edge) else {
            return zero;
        };
        let feed = &mut cutter.feed;
        let pinch = self.hand.pinch_point(self.hand_arm.pad);
        let pads = {
            let t = self.gripper_arm.tool();
            t.translation.vector + t.rotation * Vec3::z() * self.gripper_arm.pad
        };
        if self.hand.just_closed && self.hand.grip == Grip::Empty && feed.grasp(HAND, edge, &pinch)
        {
            self.hand.grip = Grip::Flap;
        }
        if gripper_just_closed && !self.gripper.holds_strip {
            feed.grasp(GRIPPER, edge, &pads);
        }
        // A flap in the pinch may be the old dressing's, not the roll's tape.
        let hand_on_tape = self.hand.holds_flap() && feed.held_at(HAND).is_some();
        let points = [
            hand_on_tape.then_some(pinch),
            gripper_closed.then_some(pads),
        ];
        let capacity = [self.hand.hold_capacity(), self.gripper.hold_capacity()];
        let holding = feed.step(points, capacity, PERIOD.as_secs_f64());
        if hand_on_tape && !holding[HAND] {
            // Slipped out: the fingers close on nothing.
            self.hand.grip = Grip::Empty;
        }
        (feed.forces(), feed.stiffness())
    }

    /// The pinch's grasp of the dressing's flap: taken as the fingers close near it (a
    /// miss elsewhere), let go as they open.
    fn grasp_flap(&mut self) {
        let pinch = self.pinch_point();
        let (Some(edge), Some(dressing)) = (&self.inspector.edge, &mut self.inspector.dressing)
        else {
            return;
        };
        if !self.hand.holds_flap() && dressing.held() {
            dressing.release();
        }
        // A torn dressing's flap came away: what is left has no lifted end to pinch.
        if !self.torn
            && self.hand.just_closed
            && self.hand.grip == Grip::Empty
            && dressing.grasp(edge, &pinch)
        {
            self.hand.grip = Grip::Flap;
        }
    }

    /// The held flap's step: the front moves on and the flap pulls the pinch; a pull above
    /// what the pinch holds slips the flap out. Returns the pull on the hand's tool and
    /// its stiffness.
    fn peel_dressing(&mut self) -> (Vec3, nalgebra::Matrix3<f64>) {
        let zero = (Vec3::zeros(), nalgebra::Matrix3::zeros());
        let pinch = self.pinch_point();
        let (Some(edge), Some(dressing)) = (&mut self.inspector.edge, &mut self.inspector.dressing)
        else {
            return zero;
        };
        if !dressing.held() {
            return zero;
        }
        let capacity = self.hand.hold_capacity();
        if !dressing.step(edge, &pinch, capacity, PERIOD.as_secs_f64()) {
            // Slipped out: the fingers close on nothing.
            self.hand.grip = Grip::Empty;
            return zero;
        }
        let tear = self
            .scenario
            .faults
            .iter()
            .enumerate()
            .find_map(|(i, f)| match *f {
                Fault::TapeTear { at_mm } => Some((i, at_mm * 1e-3)),
                _ => None,
            });
        if let Some((fault, at)) = tear
            && !self.torn
            && edge.lifted() >= at
        {
            // Torn across at the front: the flap in the hand holds nothing that is stuck.
            dressing.release();
            self.hand.grip = Grip::Empty;
            self.torn = true;
            let now = self.clock.now().as_secs_f64();
            self.log_fault(fault, now);
            return zero;
        }
        (dressing.force(), dressing.stiffness())
    }

    /// Set the window faults' effects on the devices at time `t`; returns the F/T
    /// sensor's (dropout, extra force along −z).
    fn apply_faults(&mut self, t: f64) -> (bool, f64) {
        if self.scenario.faults.is_empty() {
            return (false, 0.0);
        }
        let (fx, acting) = faults::effects(&self.scenario.faults, t);
        for i in acting {
            self.log_fault(i, t);
        }
        for cam in [&mut self.wrist, &mut self.scene] {
            cam.blind = fx.no_tape;
            cam.shift = Vec3::x() * fx.mask_shift;
        }
        self.scanner.hole = fx.scan_hole.map(|r| (self.anatomy.wound, r));
        self.scanner.nan = fx.scan_nan;
        for (arm, (down, locked)) in [&mut self.hand_arm, &mut self.gripper_arm]
            .into_iter()
            .zip(fx.down.into_iter().zip(fx.ik_locked))
        {
            arm.ik_locked = locked;
            if let Some(why) = down {
                arm.break_down(why.to_string());
            }
        }
        (fx.dropout, fx.push)
    }

    /// A tool sphere's contact with the skin or the dispenser's roll, whichever it presses
    /// deeper, and whether that is the roll (`tool`: 0 the fingertip, 1 the gripper).
    ///
    /// The closest-point query is most of a step's cost, so a tool known to be far from a
    /// surface skips it: the signed distance to a closed surface changes no faster than
    /// the point moves, so a tool that was `d` away and has moved `m` is still at least
    /// `d − m` away. It is skipped only while that bound exceeds twice the sphere's radius:
    /// the contact test uses the smooth (vertex-interpolated) normal, which could report a
    /// contact a little beyond the radius only where it tilts more than 60° from the
    /// direction to the surface (no mesh of ours comes near that).
    fn touch(
        &mut self,
        tool: usize,
        center: Vec3,
        radius: f64,
        v: Vec3,
    ) -> (Option<crate::contact::Contact>, bool) {
        let near = |mesh: &SurfaceMesh, tissue: &Tissue, seen: &mut Option<(Vec3, f64)>| {
            if let Some((at, d)) = *seen
                && d - (center - at).norm() > 2.0 * radius
            {
                return None;
            }
            let q = mesh.closest(&center);
            *seen = Some((center, q.distance));
            sphere_contact_at(&q, tissue, center, radius, v)
        };
        let [skin_seen, roll_seen] = &mut self.clearance[tool];
        let skin = near(&self.skin, &self.tissue, skin_seen);
        let roll = self
            .roll_surface
            .as_ref()
            .and_then(|(mesh, tissue)| near(mesh, tissue, roll_seen));
        match (skin, roll) {
            (Some(s), Some(r)) if r.depth > s.depth => (Some(r), true),
            (None, Some(r)) => (Some(r), true),
            (s, _) => (s, false),
        }
    }

    /// Contacts, sensors and cameras from the arms' current state.
    fn sense(&mut self) {
        let now = self.clock.now();
        let dt = PERIOD.as_secs_f64();
        let hand_tool = self.hand_arm.tool();
        let tip = hand_tool.translation.vector;
        let v = self.hand_arm.state().tool_velocity;
        let (hand_contact, on_roll) = self.touch(0, tip, FINGERTIP_RADIUS, v);
        self.hand_contact = hand_contact;
        self.hand_on_roll = on_roll;
        self.hand_arm.contact = self.hand_contact;
        self.hand_arm.contact_force = self.tip_contact_force();
        let g = self.gripper_arm.tool().translation.vector;
        let gv = self.gripper_arm.state().tool_velocity;
        let (gc, gripper_on_roll) = self.touch(1, g, GRIPPER_RADIUS, gv);
        self.gripper_on_roll = gripper_on_roll;
        self.gripper_arm.contact = gc;
        self.gripper_arm.contact_force = gc.map(|c| c.force(&gv)).unwrap_or_else(Vec3::zeros);
        // Noise is drawn every step whatever happens, so faults do not shift the stream.
        let noise = Wrench {
            force: Vec3::from_fn(|_, _| self.force_noise.sample(&mut self.rng)),
            torque: Vec3::from_fn(|_, _| self.torque_noise.sample(&mut self.rng)),
        };
        let (dropout, spike) = self.apply_faults(now.as_secs_f64());
        let sensor = hand_tool * along_z(-SENSOR_BEHIND_TIP);
        if !dropout {
            let point = self.hand_contact.map(|c| c.point).unwrap_or(tip);
            // The sensor sits between arm and hand: it feels the skin on the fingertip and
            // the pull of a tape the hand holds.
            let force = self.tip_contact_force()
                + self.hand_arm.tape_force
                + self.hand_arm.peel_force()
                + Vec3::new(0.0, 0.0, -spike);
            self.ft.measure(now, sensor, force, point, noise);
        }
        self.ft.now = now;
        self.hand.step(dt, hand_tool);
        self.wrist.pose = wrist_camera(&hand_tool);
        self.wrist.fingertip = Some((tip, FINGERTIP_RADIUS));
        self.wrist.now = now;
        self.scene.fingertip = Some((tip, FINGERTIP_RADIUS));
        self.scene.now = now;
    }
}

/// Stream tag of the dispenser roll's adhesion field, apart from the skin strip's.
const DISPENSER_STREAM: u64 = 0xD15E;

/// Shortest gap between a dispenser's roll and the skin, m: a roll touching the patient
/// would be a tray put in the wrong place, and contacts could not tell the two apart.
const DISPENSER_CLEARANCE: f64 = 0.01;

/// The dispenser's roll for a patient: the roll, its outer layer and its surface, standing
/// on the table at `at_mm` from the wound; an error when it would touch the skin.
fn dispenser_roll(
    d: &crate::scenario::Dispenser,
    anatomy: &Anatomy,
    res: crate::anatomy::Resolution,
) -> Result<
    (
        crate::scenario::Dispenser,
        crate::tape::RollArc,
        SurfaceMesh,
    ),
    SimError,
> {
    let at = anatomy.wound + Vec3::new(d.at_mm.0, d.at_mm.1, 0.0) * 1e-3;
    let arc = d.roll.arc(at);
    let mesh = d.roll.mesh(at, res).map_err(|e| SimError::Mesh {
        path: format!("dispenser roll {:?}", d.roll),
        message: e.to_string(),
    })?;
    if let Some(message) = too_close(d, &mesh, anatomy) {
        return Err(SimError::Scenario {
            path: "scenario".into(),
            line: 1,
            column: 1,
            message,
        });
    }
    Ok((*d, arc, mesh))
}

/// Why the dispenser `d` cannot stand where it is beside this patient, if it cannot: for
/// checking a scenario file where the dispenser is written.
pub(crate) fn dispenser_too_close(
    d: &crate::scenario::Dispenser,
    anatomy: &Anatomy,
    res: crate::anatomy::Resolution,
) -> Option<String> {
    let at = anatomy.wound + Vec3::new(d.at_mm.0, d.at_mm.1, 0.0) * 1e-3;
    match d.roll.mesh(at, res) {
        Ok(mesh) => too_close(d, &mesh, anatomy),
        Err(e) => Some(format!("the dispenser's roll cannot be built: {e}")),
    }
}

/// The roll's gap to the skin when it is under [`DISPENSER_CLEARANCE`], in words.
fn too_close(
    d: &crate::scenario::Dispenser,
    roll: &SurfaceMesh,
    anatomy: &Anatomy,
) -> Option<String> {
    let gap = roll
        .vertices()
        .iter()
        .map(|v| (v - anatomy.mesh.closest(v).point).norm())
        .fold(f64::INFINITY, f64::min);
    (gap < DISPENSER_CLEARANCE).then(|| {
        format!(
            "dispenser.at_mm {:?}: the roll would stand {:.0} mm from the skin; it needs {:.0} mm",
            d.at_mm,
            gap * 1e3,
            DISPENSER_CLEARANCE * 1e3
        )
    })
}

/// One mesh of two, for the cameras.
fn merge(a: &SurfaceMesh, b: &SurfaceMesh) -> Result<SurfaceMesh, SimError> {
    let mut vertices = a.vertices();
    let offset = vertices.len() as u32;
    vertices.extend(b.vertices());
    let triangles = a
        .triangles()
        .iter()
        .copied()
        .chain(b.triangles().iter().map(|t| t.map(|i| i + offset)))
        .collect();
    SurfaceMesh::new(vertices, triangles).map_err(|e| SimError::Mesh {
        path: "skin and dispenser".into(),
        message: e.to_string(),
    })
}

/// The wrist camera: 6 cm behind and 4 cm beside the fingertip, looking along the tool z.
fn wrist_camera(tool: &Pose) -> Pose {
    tool * Pose::from_parts(
        Translation3::new(0.0, -0.04, -0.06),
        UnitQuaternion::from_euler_angles(-0.5, 0.0, 0.0),
    )
}

impl Hal for Sim {
    fn arm(&mut self, id: ArmId) -> Result<&mut dyn Arm, HalError> {
        Ok(match id {
            ArmId::Hand => &mut self.hand_arm,
            ArmId::Gripper => &mut self.gripper_arm,
        })
    }
    fn hand(&mut self) -> Result<&mut dyn Hand, HalError> {
        Ok(&mut self.hand)
    }
    fn force_torque(&mut self) -> Result<&mut dyn ForceTorque, HalError> {
        Ok(&mut self.ft)
    }
    fn camera(&mut self, id: CameraId) -> Result<&mut dyn Camera, HalError> {
        Ok(match id {
            CameraId::Wrist => &mut self.wrist,
            CameraId::Scene => &mut self.scene,
        })
    }
    fn scanner(&mut self) -> Result<&mut dyn SurfaceScanner, HalError> {
        Ok(&mut self.scanner)
    }
    fn gripper(&mut self) -> Result<&mut dyn hal::Gripper, HalError> {
        Ok(&mut self.gripper)
    }
    fn tape_inspector(&mut self) -> Result<&mut dyn hal::TapeInspector, HalError> {
        Ok(&mut self.inspector)
    }
    /// The roll's dispenser blade; a missing device without a roll.
    fn cutter(&mut self) -> Result<&mut dyn hal::Cutter, HalError> {
        match &mut self.cutter {
            Some(c) => Ok(c),
            None => Err(HalError::MissingDevice("cutter")),
        }
    }
    fn clock(&self) -> &dyn Clock {
        &self.clock
    }
    fn control_period(&self) -> Duration {
        PERIOD
    }
    fn control_step(&mut self) -> Result<(), HalError> {
        self.clock.advance(PERIOD);
        let now = self.clock.now();
        let dt = PERIOD.as_secs_f64();
        self.hand_arm.step(now, dt);
        self.gripper_arm.step(now, dt);
        self.sense();
        self.step_tape();
        Ok(())
    }
}
