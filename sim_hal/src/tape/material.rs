//! The tape's material and the adhesion model's parameters, with where each value comes from.

use serde::{Deserialize, Serialize};

use super::peel::kendall_force;

/// A strip of tape held between the two grippers at the start of a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeldTape {
    /// Length between the two grips, mm (the paper cuts 150–400 mm).
    pub length_mm: f64,
    /// Width, mm (3M Micropore in the paper: 25 mm).
    #[serde(default = "width_25")]
    pub width_mm: f64,
}

fn width_25() -> f64 {
    25.0
}

/// Mechanical and adhesive properties of a tape strip (defaults: 25 mm 3M Micropore).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TapeMaterial {
    /// Simulation element length, m. 1 mm: the planner's default element, fine enough
    /// that one element's gap is 0.25–0.7 % of a 150–400 mm strip.
    pub element: f64,
    /// Width b, m.
    pub width: f64,
    /// Axial stiffness E·A, N (force per unit strain). Micropore is a non-woven rayon
    /// backing: 3M's data give ≈ 10 N/cm (25 N per 25 mm) tensile strength at ≈ 10 %
    /// elongation, so E·A ≈ 25 N / 0.1 = 250 N for 25 mm (taken as linear).
    pub axial_stiffness: f64,
    /// Adhesion distance ε, m: an element whose centre comes this close to the skin while
    /// its span is taut sticks. 0.1 mm ≈ the adhesive layer's thickness (Micropore's
    /// acrylic adhesive and backing together are ≈ 0.1–0.2 mm), and the planner's ε.
    pub epsilon: f64,
    /// Slack below which a span still counts as taut, m: half an element. The model folds
    /// whole elements, so a fold is the excess rounded to elements; less than half an
    /// element of excess rounds to no fold (a crease below the model's resolution).
    pub slack_tolerance: f64,
    /// Adhesion energy on skin G_c at full contact, J/m². From the 180° peel force of
    /// surgical tapes on skin, 0.9–2.1 N per 25 mm (the values the issue cites; Karwoski
    /// & Plaut 2004, "Experiments on peeling adhesive tapes from human forearms", report
    /// forearm peaks of 3.6 N per 25.4 mm): the mid value 1.5 N/25 mm = 60 N/m, and
    /// Kendall's inextensible limit at 180° gives G_c = (F/b)(1 − cos θ) = 120 J/m².
    pub adhesion_energy: f64,
    /// Fraction of full adhesion a pressure-sensitive adhesive reaches when it only
    /// touches (no pressure). PSAs wet the skin partly on contact and more under
    /// pressure; 0.5 is an assumption (no published value for Micropore on skin).
    pub contact_adhesion: f64,
    /// Pressure at which adhesion reaches full strength, Pa. 10 kPa ≈ a light finger
    /// press (1 N on 1 cm²), the pressure clinicians smooth tape with — an assumption.
    pub full_adhesion_pressure: f64,
}

impl Default for TapeMaterial {
    fn default() -> Self {
        TapeMaterial {
            element: 0.001,
            width: 0.025,
            axial_stiffness: 250.0,
            epsilon: 1e-4,
            slack_tolerance: 5e-4,
            adhesion_energy: 120.0,
            contact_adhesion: 0.5,
            full_adhesion_pressure: 10_000.0,
        }
    }
}

impl TapeMaterial {
    /// Force that peels a front of adhesion fraction `w` pulled at `theta` from the skin,
    /// N: Kendall's thin-film law (F/b)²/(2Eh) + (F/b)(1 − cos θ) − w·G_c = 0 solved for F,
    /// with E·h = E·A / b. At 90° and above it is ≈ b·G/(1 − cos θ); pulled along the skin
    /// (θ → 0) the tape's stretch bounds it at b·√(2·E·h·G).
    pub fn peel_force(&self, w: f64, theta: f64) -> f64 {
        let g = w.max(0.0) * self.adhesion_energy;
        kendall_force(g, self.membrane_stiffness(), self.width, theta)
    }

    /// Membrane stiffness E·h = E·A / b, N/m (Kendall's elastic term; 10 kN/m for
    /// Micropore's 250 N per 25 mm).
    pub fn membrane_stiffness(&self) -> f64 {
        self.axial_stiffness / self.width
    }

    /// Adhesion fraction reached under contact pressure `p`, Pa:
    /// w = w₀ + (1 − w₀)·min(1, p / p_full).
    pub fn adhesion(&self, p: f64) -> f64 {
        let w0 = self.contact_adhesion;
        w0 + (1.0 - w0) * (p.max(0.0) / self.full_adhesion_pressure).min(1.0)
    }
}
