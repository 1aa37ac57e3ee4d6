//! The constraint residuals of a plan (the paper's C_length, C_tension, C_wrinkle).

/// Largest violation of each constraint over the whole numerical process.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Residuals {
    /// Inextensibility: max over neighbours of | ‖p_j − p_{j−1}‖ − l_e |, m.
    pub length: f64,
    /// Tension: max over steps of | ‖p_end − p_pivot‖ − Σ ‖p_k − p_{k−1}‖ | over the free
    /// span, m (zero when the free span is straight, i.e. taut).
    pub tension: f64,
    /// Wrinkle: max over steps of | v·z |, the rotation axis against the pivot's normal
    /// (zero when the free span only pitches towards the skin, never yaws).
    pub wrinkle: f64,
}
