//! The preview before Start: each strip of the chosen pattern planned on the site's skin
//! by the placement planner the skills use (`StripSlot`'s slots, Algorithm 1, the
//! grippers' timed paths), and whether both arms reach each strip.

pub mod reach;
pub mod svg;

use std::sync::Arc;

use hal::{ArmId, Vec3};
use sim_hal::Sim;
use skills::placement::{Execution, PlanParams, gripper_paths, plan};
use skills::tape::strip_slot::Pattern;

use crate::catalog::{self, Procedure};
use crate::console::error::ConsoleError;
use crate::run::procedure_tree;

/// The planner's element length, mm (BimanualPlace's default `element_mm`).
const ELEMENT_MM: f64 = 1.0;

/// One strip as planned.
#[derive(Clone, Debug)]
pub struct StripPreview {
    /// Its number in the pattern, from 1.
    pub number: usize,
    /// Its elements on the skin, start to end (world frame, m); empty if it has no plan.
    pub points: Vec<Vec3>,
    /// Elements that bridge a hollow instead of lying on the skin.
    pub bridged: usize,
    /// Why it could not be planned, if it could not.
    pub unplanned: Option<String>,
    /// (arm, reachable or why not), the hand arm (start side) first.
    pub reach: Vec<(&'static str, Result<(), String>)>,
}

impl StripPreview {
    /// Planned and reached by both arms.
    pub fn ok(&self) -> bool {
        self.unplanned.is_none() && self.reach.iter().all(|(_, r)| r.is_ok())
    }
}

/// What the preview shows: the skin around the wound, the pad and every strip.
#[derive(Clone, Debug)]
pub struct Preview {
    /// The skin's triangles near the wound (world frame, m).
    pub skin: Vec<[Vec3; 3]>,
    /// The wound's centre on the skin.
    pub wound: Vec3,
    /// The site's usual wound place, which the clinician's offset moves it from.
    pub usual: Vec3,
    /// The wound's size (its widest), m.
    pub wound_size: f64,
    /// Side of the gauze pad, m.
    pub gauze: f64,
    /// The strips, in the order they are placed.
    pub strips: Vec<StripPreview>,
}

impl Preview {
    /// Every strip planned and reachable.
    pub fn ok(&self) -> bool {
        self.strips.iter().all(StripPreview::ok)
    }
}

/// The skills' pattern for the catalog's parameters.
fn pattern(p: &catalog::Parameters) -> Pattern {
    match p.pattern {
        catalog::Pattern::Single => Pattern::Single,
        catalog::Pattern::Parallel => Pattern::Parallel {
            count: p.strips as usize,
            spacing: p.spacing_mm * 1e-3,
        },
        catalog::Pattern::Surround => Pattern::Surround {
            gauze: p.gauze_mm * 1e-3,
        },
    }
}

/// Plan every strip of `procedure` (its parameters as the clinician set them) on its
/// world's skin, and check both arms reach each.
pub fn preview(procedure: &Procedure) -> Result<Preview, ConsoleError> {
    let params = procedure.parameters;
    // The strips' direction is the procedure tree's `dir`, as StripSlot reads it.
    let loaded = procedure_tree(procedure)?;
    let dir = loaded
        .tree
        .blackboard()
        .get::<Arc<[f64]>>("dir")
        .ok()
        .filter(|d| d.len() == 3)
        .map_or(Vec3::y(), |d| Vec3::new(d[0], d[1], 0.0));
    let dir = dir.try_normalize(1e-9).unwrap_or_else(Vec3::y);
    let scenario = procedure.world(None).map_err(crate::Error::from)?;
    let mut sim = Sim::new(scenario).map_err(crate::Error::from)?;
    let anatomy = sim.truth().anatomy();
    let wound = anatomy.wound;
    let mesh = anatomy.mesh.clone();
    let pattern = pattern(&params);
    let planner = PlanParams {
        length: params.strip_length_mm * 1e-3,
        element: ELEMENT_MM * 1e-3,
        ..PlanParams::default()
    };
    let execution = Execution {
        grip_offset: 0.5 * ELEMENT_MM * 1e-3,
        ..Execution::default()
    };
    let mut strips = Vec::with_capacity(pattern.slots());
    for slot in 0..pattern.slots() {
        let mut strip = StripPreview {
            number: slot + 1,
            points: Vec::new(),
            bridged: 0,
            unplanned: None,
            reach: Vec::new(),
        };
        let planned = pattern
            .slot(slot, wound, dir)
            .and_then(|(at, d)| plan(&mesh, at, d, &planner).map_err(|e| e.to_string()))
            .and_then(|p| {
                gripper_paths(&p, &execution)
                    .map(|g| (p, g))
                    .map_err(|e| e.to_string())
            });
        match planned {
            Ok((p, paths)) => {
                strip.bridged = p.bridged.iter().filter(|b| **b).count();
                strip.points = p.positions;
                for (name, id, path) in [
                    ("hand arm", ArmId::Hand, &paths.start),
                    ("gripper arm", ArmId::Gripper, &paths.end),
                ] {
                    strip
                        .reach
                        .push((name, reach::arm_follows(&mut sim, id, path)));
                }
            }
            Err(why) => strip.unplanned = Some(why),
        }
        strips.push(strip);
    }
    let half = 0.5 * params.strip_length_mm * 1e-3 + 0.04;
    let near = |v: &Vec3| (v.x - wound.x).abs() < half && (v.y - wound.y).abs() < half;
    let vertices = mesh.vertices();
    let skin = mesh
        .triangles()
        .iter()
        .map(|t| t.map(|i| vertices[i as usize]))
        .filter(|t| t.iter().any(near))
        .collect();
    Ok(Preview {
        skin,
        wound,
        usual: wound - Vec3::new(params.wound_offset_mm.0, params.wound_offset_mm.1, 0.0) * 1e-3,
        wound_size: params.wound_mm * 1e-3,
        gauze: params.gauze_mm * 1e-3,
        strips,
    })
}
