//! Differential inverse kinematics as a small QP, in the style of mink and pink.
//!
//! Each step solves for the joint displacement `dq` that minimises
//!
//! ```text
//! ½‖J dq − e‖²_W  +  ½ w_post ‖dq − (q_post − q)‖²  +  ½ (λ + μ) ‖dq‖²
//! ```
//!
//! (frame task, posture task, damping; μ = `lm_damping`·eᵀWe grows with the error, as in
//! Levenberg–Marquardt) subject to the joint position limits, shrunk by a margin, and the
//! velocity limits over the step: `max(q_min + m − q, −v_max dt) ≤ dq ≤ min(q_max − m − q,
//! v_max dt)`. [`solve`] repeats steps until the pose is within tolerance.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DataUpdateError, DefaultSettings, DefaultSolution, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT,
};
use nalgebra::{SMatrix, Vector6};
use thiserror::Error;

use super::chain::{Chain, pose_is_finite};
use crate::types::{JOINTS, JointVector, Pose};

/// Entries of the upper triangle of the 7×7 Hessian, stored densely.
const P_NNZ: usize = JOINTS * (JOINTS + 1) / 2;
/// Inequality rows: an upper and a lower bound per joint.
const ROWS: usize = 2 * JOINTS;
/// Smallest fraction of `dt` that [`IkSolver::solve`] shrinks a rejected step to.
pub const MIN_TRUST: f64 = 1.0 / 64.0;

/// Weights, limits and stopping rules of the differential IK.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkConfig {
    /// Weight of the position error (per m²).
    pub position_weight: f64,
    /// Weight of the orientation error (per rad²).
    pub orientation_weight: f64,
    /// Weight of the posture task.
    pub posture_weight: f64,
    /// Nominal posture. `None` anchors the posture task at the current configuration of
    /// each step, so that it only damps motion; a nominal posture pulls the arm toward it
    /// in the frame task's null space, and biases the frame task by about
    /// `posture_weight·‖q_post − q‖/σ_min(J)` where the two compete.
    pub posture: Option<JointVector>,
    /// Constant damping λ on ‖dq‖².
    pub damping: f64,
    /// Error-proportional damping: μ = `lm_damping`·eᵀWe.
    pub lm_damping: f64,
    /// Distance kept from the position limits, rad.
    pub limit_margin: f64,
    /// Time one step of [`solve`] stands for, s: each step moves at most `v_max·dt`.
    pub dt: f64,
    /// Position error accepted as reached, m.
    pub position_tolerance: f64,
    /// Orientation error accepted as reached, rad.
    pub orientation_tolerance: f64,
    /// QP steps [`solve`] solves before it gives up.
    pub max_iterations: usize,
}

impl Default for IkConfig {
    fn default() -> Self {
        IkConfig {
            position_weight: 1.0,
            orientation_weight: 1.0,
            // A nominal posture pulls against the frame task outside the Jacobian's null
            // space; small against the task weights, the pose it settles at stays within
            // µm of the target away from singularities, while it still dominates the
            // damping in the null space.
            posture_weight: 1e-6,
            posture: None,
            damping: 1e-8,
            lm_damping: 1.0,
            limit_margin: 1e-3,
            dt: 0.1,
            position_tolerance: 1e-4,
            orientation_tolerance: 0.1_f64.to_radians(),
            max_iterations: 200,
        }
    }
}

/// A configuration that reaches the target within tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSolution {
    /// Joint positions, rad.
    pub q: JointVector,
    /// QP steps solved, rejected ones included (0 when the start already reached the
    /// target).
    pub iterations: usize,
    /// Remaining position error, m.
    pub position_error: f64,
    /// Remaining orientation error, rad.
    pub orientation_error: f64,
}

/// Why an IK step or solve gave no configuration.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IkError {
    /// An input with NaN or infinite values.
    #[error("the {0} is not finite")]
    NonFinite(&'static str),
    /// A configuration value out of its range.
    #[error("invalid IK configuration: {0}")]
    InvalidConfig(&'static str),
    /// The start configuration violates a joint limit.
    #[error("joint {joint} starts at {position} rad, outside its limits [{lower}, {upper}]")]
    OutsideLimits {
        /// Joint index, 0-based.
        joint: usize,
        /// Its position, rad.
        position: f64,
        /// Lower limit, rad.
        lower: f64,
        /// Upper limit, rad.
        upper: f64,
    },
    /// The target was not reached; the closest configuration found is given.
    #[error(
        "target unreachable: after {iterations} steps the closest pose is {:.3} mm and {:.3}° away",
        position_error * 1e3,
        orientation_error.to_degrees()
    )]
    Unreachable {
        /// Steps taken.
        iterations: usize,
        /// Position error at the closest configuration, m.
        position_error: f64,
        /// Orientation error at the closest configuration, rad.
        orientation_error: f64,
        /// The closest configuration.
        closest: JointVector,
    },
    /// The QP solver did not solve the step.
    #[error("the QP solver stopped with status {0:?}")]
    Solver(SolverStatus),
    /// The QP solver refused the problem data.
    #[error("the QP solver rejected the problem: {0}")]
    Setup(String),
}

/// The 6-D error that takes `current` to `target` in the base frame: position difference
/// (m), then the rotation vector of `target · current⁻¹` (rad).
pub fn pose_error(current: &Pose, target: &Pose) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Position error (m) and orientation error (rad) between two poses.
pub fn pose_distance(current: &Pose, target: &Pose) -> (f64, f64) {
    (
        (target.translation.vector - current.translation.vector).norm(),
        current.rotation.angle_to(&target.rotation),
    )
}

/// One IK step from `q` toward `target` over `dt` seconds; returns `q + dq`.
pub fn ik_step(
    chain: &Chain,
    q: &JointVector,
    target: &Pose,
    dt: f64,
    cfg: &IkConfig,
) -> Result<JointVector, IkError> {
    IkSolver::new(chain, *cfg)?.step(q, target, dt)
}

/// Steps from `q0` until `target` is reached within tolerance or the steps run out.
pub fn solve(
    chain: &Chain,
    q0: &JointVector,
    target: &Pose,
    cfg: &IkConfig,
) -> Result<IkSolution, IkError> {
    IkSolver::new(chain, *cfg)?.solve(q0, target)
}

/// A differential IK solver for one chain, keeping its QP workspace between steps.
pub struct IkSolver<'a> {
    chain: &'a Chain,
    cfg: IkConfig,
    qp: Qp,
}

impl std::fmt::Debug for IkSolver<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IkSolver")
            .field("chain", &self.chain)
            .field("cfg", &self.cfg)
            .finish_non_exhaustive()
    }
}

impl<'a> IkSolver<'a> {
    /// A solver for `chain`, rejecting negative or non-finite weights and tolerances.
    pub fn new(chain: &'a Chain, cfg: IkConfig) -> Result<Self, IkError> {
        check_config(&cfg)?;
        if let Some(p) = &cfg.posture
            && !p.iter().all(|v| v.is_finite())
        {
            return Err(IkError::NonFinite("posture"));
        }
        Ok(IkSolver {
            chain,
            cfg,
            qp: Qp::default(),
        })
    }

    /// The configuration in use.
    pub fn config(&self) -> &IkConfig {
        &self.cfg
    }

    /// One step from `q` toward `target` over `dt` seconds; returns `q + dq`.
    pub fn step(
        &mut self,
        q: &JointVector,
        target: &Pose,
        dt: f64,
    ) -> Result<JointVector, IkError> {
        self.check_inputs(q, target)?;
        self.step_unchecked(q, target, dt)
    }

    /// Steps from `q0` until `target` is reached within tolerance or the steps run out.
    ///
    /// A step that does not lower the task error is retried over half the time, down to
    /// [`MIN_TRUST`] of `dt`: the velocity bound is the step's trust region, and near
    /// singularities a full linearised step overshoots and can cycle between two
    /// configurations forever.
    pub fn solve(&mut self, q0: &JointVector, target: &Pose) -> Result<IkSolution, IkError> {
        self.check_inputs(q0, target)?;
        let cfg = self.cfg;
        let cost = |(pos, ori): (f64, f64)| {
            cfg.position_weight * pos * pos + cfg.orientation_weight * ori * ori
        };
        let mut q = *q0;
        let mut err = pose_distance(&self.chain.fk(&q), target);
        let mut dt = cfg.dt;
        let mut steps = 0;
        loop {
            if err.0 <= cfg.position_tolerance && err.1 <= cfg.orientation_tolerance {
                return Ok(IkSolution {
                    q,
                    iterations: steps,
                    position_error: err.0,
                    orientation_error: err.1,
                });
            }
            if steps == cfg.max_iterations {
                break;
            }
            let next = self.step_unchecked(&q, target, dt)?;
            steps += 1;
            let next_err = pose_distance(&self.chain.fk(&next), target);
            if cost(next_err) < cost(err) {
                q = next;
                err = next_err;
                dt = (dt * 2.0).min(cfg.dt);
            } else if dt > cfg.dt * MIN_TRUST {
                dt *= 0.5;
            } else {
                // Not even a short step lowers the error: a joint limit, a singularity or
                // the edge of the workspace holds the arm here.
                break;
            }
        }
        Err(IkError::Unreachable {
            iterations: steps,
            position_error: err.0,
            orientation_error: err.1,
            closest: q,
        })
    }

    fn check_inputs(&self, q: &JointVector, target: &Pose) -> Result<(), IkError> {
        if !q.iter().all(|v| v.is_finite()) {
            return Err(IkError::NonFinite("joint configuration"));
        }
        if !pose_is_finite(target) {
            return Err(IkError::NonFinite("target pose"));
        }
        for (i, j) in self.chain.joints().iter().enumerate() {
            if q[i] < j.lower || q[i] > j.upper {
                return Err(IkError::OutsideLimits {
                    joint: i,
                    position: q[i],
                    lower: j.lower,
                    upper: j.upper,
                });
            }
        }
        Ok(())
    }

    fn step_unchecked(
        &mut self,
        q: &JointVector,
        target: &Pose,
        dt: f64,
    ) -> Result<JointVector, IkError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(IkError::InvalidConfig("the step time must be positive"));
        }
        let cfg = &self.cfg;
        let posture = cfg.posture.unwrap_or(*q);
        let (pose, jac) = self.chain.fk_jacobian(q);
        let e = pose_error(&pose, target);
        let w = Vector6::new(
            cfg.position_weight,
            cfg.position_weight,
            cfg.position_weight,
            cfg.orientation_weight,
            cfg.orientation_weight,
            cfg.orientation_weight,
        );
        let wj: SMatrix<f64, 6, JOINTS> = SMatrix::from_fn(|r, c| w[r] * jac[(r, c)]);
        let hessian = jac.transpose() * wj;
        let we = e.component_mul(&w);
        let mu = cfg.lm_damping * e.dot(&we);
        let diag = cfg.posture_weight + cfg.damping + mu;
        let gradient = jac.transpose() * we + (posture - q) * cfg.posture_weight;

        let mut k = 0;
        for c in 0..JOINTS {
            for r in 0..=c {
                self.qp.p[k] = hessian[(r, c)] + if r == c { diag } else { 0.0 };
                k += 1;
            }
            self.qp.q[c] = -gradient[c];
        }
        let mut lo = JointVector::zeros();
        let mut hi = JointVector::zeros();
        for (i, j) in self.chain.joints().iter().enumerate() {
            let v = j.max_velocity * dt;
            // Inside the margin band already (allowed: the hard limits hold), a joint may
            // only move back toward the interior; the bounds always contain dq = 0.
            hi[i] = (j.upper - cfg.limit_margin - q[i]).max(0.0).min(v);
            lo[i] = (j.lower + cfg.limit_margin - q[i]).min(0.0).max(-v);
            self.qp.b[i] = hi[i];
            self.qp.b[JOINTS + i] = -lo[i];
        }
        let x = self.qp.solve()?;
        // Interior-point iterates meet the bounds only to the solver's tolerance.
        let dq = JointVector::from_fn(|i, _| x[i].clamp(lo[i], hi[i]));
        Ok(q + dq)
    }
}

fn check_config(cfg: &IkConfig) -> Result<(), IkError> {
    let nonneg = |v: f64| v.is_finite() && v >= 0.0;
    let positive = |v: f64| v.is_finite() && v > 0.0;
    if !(nonneg(cfg.position_weight) && nonneg(cfg.orientation_weight)) {
        return Err(IkError::InvalidConfig(
            "task weights must be finite and non-negative",
        ));
    }
    if cfg.position_weight + cfg.orientation_weight <= 0.0 {
        return Err(IkError::InvalidConfig(
            "at least one task weight must be positive",
        ));
    }
    if !(nonneg(cfg.posture_weight) && nonneg(cfg.damping) && nonneg(cfg.lm_damping)) {
        return Err(IkError::InvalidConfig(
            "posture weight and damping must be finite and non-negative",
        ));
    }
    if !nonneg(cfg.limit_margin) {
        return Err(IkError::InvalidConfig(
            "the limit margin must be finite and non-negative",
        ));
    }
    if !positive(cfg.dt) {
        return Err(IkError::InvalidConfig("the step time must be positive"));
    }
    if !(positive(cfg.position_tolerance) && positive(cfg.orientation_tolerance)) {
        return Err(IkError::InvalidConfig("tolerances must be positive"));
    }
    Ok(())
}

/// The QP data in clarabel's layout, and the solver built from the first step's data.
///
/// The sparsity pattern never changes (a dense upper triangle of P, `A = [I; −I]`), so
/// later steps only overwrite values: clarabel keeps its KKT ordering, symbolic
/// factorisation and equilibration instead of redoing them, which is most of the cost of
/// a problem this small.
struct Qp {
    /// Upper triangle of P, column by column.
    p: Vec<f64>,
    /// Linear cost.
    q: Vec<f64>,
    /// Bounds: `dq ≤ b[..7]` and `−dq ≤ b[7..]`.
    b: Vec<f64>,
    solver: Option<DefaultSolver<f64>>,
}

impl Default for Qp {
    fn default() -> Self {
        // clarabel's update_* take the values as Vecs; these are allocated once.
        Qp {
            p: vec![0.0; P_NNZ],
            q: vec![0.0; JOINTS],
            b: vec![0.0; ROWS],
            solver: None,
        }
    }
}

impl Qp {
    fn solve(&mut self) -> Result<[f64; JOINTS], IkError> {
        let solver = match &mut self.solver {
            Some(s) => {
                let update =
                    |r: Result<(), DataUpdateError>| r.map_err(|e| IkError::Setup(e.to_string()));
                update(s.update_P(&self.p))?;
                update(s.update_q(&self.q))?;
                update(s.update_b(&self.b))?;
                s
            }
            None => {
                let p = upper_triangle_csc(&self.p);
                let a = bounds_csc();
                let cones = [SupportedConeT::NonnegativeConeT(ROWS)];
                let settings = DefaultSettings {
                    verbose: false,
                    ..DefaultSettings::default()
                };
                let s = DefaultSolver::new(&p, &self.q, &a, &self.b, &cones, settings)
                    .map_err(|e| IkError::Setup(e.to_string()))?;
                self.solver.insert(s)
            }
        };
        solver.solve();
        let result = solution_of(&solver.solution);
        if result.is_err() {
            // A failed solve leaves nothing worth keeping; the next step starts afresh.
            self.solver = None;
        }
        result
    }
}

fn solution_of(sol: &DefaultSolution<f64>) -> Result<[f64; JOINTS], IkError> {
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        status => return Err(IkError::Solver(status)),
    }
    let mut x = [0.0; JOINTS];
    for (xi, v) in x.iter_mut().zip(&sol.x) {
        if !v.is_finite() {
            return Err(IkError::Solver(sol.status));
        }
        *xi = *v;
    }
    Ok(x)
}

/// The dense upper triangle of a 7×7 matrix in CSC form.
fn upper_triangle_csc(values: &[f64]) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(JOINTS + 1);
    let mut rowval = Vec::with_capacity(P_NNZ);
    colptr.push(0);
    for c in 0..JOINTS {
        rowval.extend(0..=c);
        colptr.push(rowval.len());
    }
    CscMatrix::new(JOINTS, JOINTS, colptr, rowval, values.to_vec())
}

/// `[I; −I]`: row i bounds dq_i from above, row 7 + i from below.
fn bounds_csc() -> CscMatrix<f64> {
    let colptr = (0..=JOINTS).map(|c| 2 * c).collect();
    let rowval = (0..JOINTS).flat_map(|c| [c, JOINTS + c]).collect();
    let nzval = (0..JOINTS).flat_map(|_| [1.0, -1.0]).collect();
    CscMatrix::new(ROWS, JOINTS, colptr, rowval, nzval)
}
