//! `redress plan`: preview one strip of tape on a site's skin — the paper's Algorithm 1,
//! its constraint residuals, the grippers' timed paths and whether both arms reach them.

use std::path::PathBuf;

use hal::{ArmId, SurfaceMesh, Vec3, Waypoint};
use serde::Serialize;
use sim_hal::{Scenario, Sim};
use skills::placement::{Execution, PlanParams, TapePlan, TurnAxis, gripper_paths, plan};

use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::cli::site_arg::SiteArg;
use crate::console::preview::reach::arm_follows;

/// Arguments of `redress plan`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Wound site whose skin the strip is planned on.
    #[arg(long, value_enum, default_value_t = SiteArg::Leg)]
    site: SiteArg,
    /// A skin mesh file (.obj, .stl; metres) instead of the site's procedural skin.
    #[arg(long, value_name = "FILE")]
    mesh: Option<PathBuf>,
    /// Placement point X,Y,Z in metres (default: the site's wound point).
    #[arg(long, value_name = "X,Y,Z", value_parser = vec3, allow_hyphen_values = true)]
    at: Option<Vec3>,
    /// Tape direction DX,DY,DZ (projected into the skin's tangent plane).
    #[arg(long, value_name = "DX,DY,DZ", value_parser = vec3, default_value = "0,1,0", allow_hyphen_values = true)]
    dir: Vec3,
    /// Tape length, mm (10–1000: the paper's strips are 150–400 mm).
    #[arg(long, value_name = "MM", default_value_t = 100.0, value_parser = within(10.0, 1000.0, "mm"))]
    length: f64,
    /// Element length, mm (0.2–10).
    #[arg(long, value_name = "MM", default_value_t = 1.0, value_parser = within(0.2, 10.0, "mm"))]
    element_mm: f64,
    /// Angle step δθ, degrees (0.01–10: smaller steps only cost time, a plan turns at most
    /// a half turn per element).
    #[arg(long, value_name = "DEG", default_value_t = 0.5, value_parser = within(0.01, 10.0, "°"))]
    step_deg: f64,
    /// Adhesion threshold ε, mm (0.01–5).
    #[arg(long, value_name = "MM", default_value_t = 0.1, value_parser = within(0.01, 5.0, "mm"))]
    epsilon_mm: f64,
    /// Turn off the concave extension (the paper's algorithm as published).
    #[arg(long)]
    convex_only: bool,
    /// Turn axis: `geodesic` (n × u, robust to scan noise) or `paper` (n_prev × n_curr).
    #[arg(long, value_enum, default_value_t = Axis::Geodesic)]
    axis: Axis,
    /// Write the whole plan (elements, both grippers' timed paths) as JSON to this file.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

/// A parser of numbers in [lo, hi] (in `unit`, for the message).
fn within(lo: f64, hi: f64, unit: &'static str) -> impl Fn(&str) -> Result<f64, String> + Clone {
    move |s| match s.parse::<f64>() {
        Ok(v) if (lo..=hi).contains(&v) => Ok(v),
        Ok(v) => Err(format!("{v} is outside {lo}–{hi} {unit}")),
        Err(_) => Err(format!(
            "expected a number in {lo}–{hi} {unit}, found {s:?}"
        )),
    }
}

/// The planner's turn axis, as the command line names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Axis {
    /// Across the tape in the tangent plane, signed towards the skin.
    Geodesic,
    /// The paper's n_prev × n_curr.
    Paper,
}

fn vec3(s: &str) -> Result<Vec3, String> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|x| x.trim().parse::<f64>()).collect();
    match v {
        Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => Ok(Vec3::new(v[0], v[1], v[2])),
        _ => Err(format!("expected three numbers X,Y,Z, found {s:?}")),
    }
}

/// The plan as written with `--json`.
#[derive(Serialize)]
struct PlanJson<'a> {
    elements: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    bridged: &'a [bool],
    iterations: usize,
    residuals: [f64; 3],
    start_gripper: Vec<WaypointJson>,
    end_gripper: Vec<WaypointJson>,
    start_tension: Vec<[f64; 3]>,
    end_tension: Vec<[f64; 3]>,
}

#[derive(Serialize)]
struct WaypointJson {
    t: f64,
    position: [f64; 3],
    /// Quaternion (x, y, z, w).
    rotation: [f64; 4],
}

fn arr(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn waypoints(w: &[Waypoint]) -> Vec<WaypointJson> {
    w.iter()
        .map(|w| {
            let q = w.pose.rotation.coords;
            WaypointJson {
                t: w.time.as_secs_f64(),
                position: arr(&w.pose.translation.vector),
                rotation: [q.x, q.y, q.z, q.w],
            }
        })
        .collect()
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let mut scenario = Scenario::new(args.site.into(), 0);
    scenario.mesh = args.mesh.clone();
    let mut sim = Sim::new(scenario)?;
    let skin: SurfaceMesh = sim.truth().anatomy().mesh.clone();
    let at = args.at.unwrap_or(sim.truth().anatomy().wound);
    let params = PlanParams {
        length: args.length * 1e-3,
        element: args.element_mm * 1e-3,
        step: args.step_deg.to_radians(),
        epsilon: args.epsilon_mm * 1e-3,
        concave: !args.convex_only,
        axis: match args.axis {
            Axis::Geodesic => TurnAxis::Geodesic,
            Axis::Paper => TurnAxis::Paper,
        },
    };
    let p: TapePlan = match plan(&skin, at, args.dir, &params) {
        Ok(p) => p,
        Err(e) => {
            writeln!(io.out, "no plan: {e}")?;
            return Ok(Exit::Failure);
        }
    };
    let bridged = p.bridged.iter().filter(|b| **b).count();
    writeln!(
        io.out,
        "strip: {} elements of {} mm, {} iterations",
        p.positions.len(),
        args.element_mm,
        p.iterations
    )?;
    writeln!(
        io.out,
        "adhered: {} of {} elements ({} bridge a hollow)",
        p.positions.len() - bridged,
        p.positions.len(),
        bridged
    )?;
    let r = p.residuals;
    writeln!(
        io.out,
        "residuals: C_length {:.1} µm, C_tension {:.1} µm, C_wrinkle {:.2e}",
        r.length * 1e6,
        r.tension * 1e6,
        r.wrinkle
    )?;
    let paths = match gripper_paths(&p, &Execution::default()) {
        Ok(g) => g,
        Err(e) => {
            writeln!(io.out, "not executable: {e}")?;
            return Ok(Exit::Failure);
        }
    };
    writeln!(
        io.out,
        "placement: {:.2} s at ≤ {} m/s",
        paths.duration().as_secs_f64(),
        Execution::default().max_speed
    )?;
    let mut reachable = true;
    for (name, id, path) in [
        ("start side (hand arm)", ArmId::Hand, &paths.start),
        ("end side (gripper arm)", ArmId::Gripper, &paths.end),
    ] {
        match arm_follows(&mut sim, id, path) {
            Ok(()) => writeln!(io.out, "{name}: reachable")?,
            Err(e) => {
                reachable = false;
                writeln!(io.out, "{name}: {e}")?;
            }
        }
    }
    if let Some(path) = &args.json {
        let doc = PlanJson {
            elements: p.positions.iter().map(arr).collect(),
            normals: p.normals.iter().map(arr).collect(),
            bridged: &p.bridged,
            iterations: p.iterations,
            residuals: [r.length, r.tension, r.wrinkle],
            start_gripper: waypoints(&paths.start),
            end_gripper: waypoints(&paths.end),
            start_tension: p.start_tension.iter().map(arr).collect(),
            end_tension: p.end_tension.iter().map(arr).collect(),
        };
        let text = serde_json::to_string_pretty(&doc)?;
        std::fs::write(path, text)?;
        writeln!(io.out, "plan written to {}", path.display())?;
    }
    Ok(if reachable {
        Exit::Success
    } else {
        Exit::Failure
    })
}
