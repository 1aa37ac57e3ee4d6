//! What the robot is doing, in plain words, from the leaf that runs.

/// A sentence for a nurse about leaf type `ty`.
pub fn activity(ty: &str) -> &'static str {
    match ty {
        "MoveTo" => "Moving an arm into place",
        "MoveHand" => "Opening or closing the hand",
        "SafeAbort" => "Stopping safely: letting go and backing off",
        "ForceBelow" => "Checking the force on the skin",
        "ScanWound" => "Scanning the skin around the wound",
        "AlignFingertip" => "Finding the tape's edge with the fingertip",
        "ScratchTapeEdge" => "Lifting the tape's edge with the fingernail",
        "GraspTape" | "GraspTail" => "Grasping the tape",
        "PeelDressing" => "Peeling the old dressing off",
        "PlaceGauze" => "Putting the gauze pad on the wound",
        "AimAtBlade" | "PullTape" | "GripSpan" | "MeasureTape" => "Taking tape from the dispenser",
        "CutTape" => "Cutting the strip",
        "StripSlot" => "Working out where the strip goes",
        "BimanualPlace" => "Laying the strip on the skin with both arms",
        "PressAlongTape" => "Pressing the strip down",
        "Confirm" => "Waiting for your approval",
        "ResumeAfterStop" => "Checking the sensors before going on",
        "Wait" => "Waiting",
        _ => "Working",
    }
}

/// A step's name for people: `remove_dressing` → `Remove dressing`.
pub fn step_name(name: &str) -> String {
    let s = name.replace('_', " ");
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => s,
    }
}

/// One of the wound's two coordinates on a site, as a nurse reads it: its name and the
/// ways its positive and negative values go.
pub struct WoundAxis {
    /// "along the leg".
    pub name: &'static str,
    /// "towards the knee".
    pub plus: &'static str,
    /// "towards the ankle".
    pub minus: &'static str,
}

/// The wound's x and y on `site`'s skin (world x and y, as the scenario's
/// `wound_offset_mm`), in words.
pub fn wound_axes(site: sim_hal::Site) -> [WoundAxis; 2] {
    use sim_hal::Site;
    let axis = |name, plus, minus| WoundAxis { name, plus, minus };
    // The robots' bases stand at x = 0 and the dispenser on the side of negative y.
    let along = match site {
        Site::LowerLeg => axis("along the leg", "towards the knee", "towards the ankle"),
        Site::PlantarSole => axis("along the sole", "towards the toes", "towards the heel"),
        Site::PosteriorHeel => axis(
            "along the heel cord",
            "towards the heel's tip",
            "towards the calf",
        ),
        Site::Hip => axis(
            "along the body",
            "away from the robots",
            "towards the robots",
        ),
    };
    let across = axis(
        "across",
        "away from the tape dispenser",
        "towards the tape dispenser",
    );
    [along, across]
}

/// Where the wound is from `site`'s usual wound place, in words: "10 mm towards the
/// knee, 5 mm towards the tape dispenser", or "at the usual place".
pub fn wound_place(site: sim_hal::Site, (x, y): (f64, f64)) -> String {
    let parts: Vec<String> = wound_axes(site)
        .iter()
        .zip([x, y])
        .filter(|(_, v)| v.abs() >= 0.5)
        .map(|(a, v)| {
            let way = if v > 0.0 { a.plus } else { a.minus };
            format!("{:.0} mm {way}", v.abs())
        })
        .collect();
    if parts.is_empty() {
        "at the usual place".into()
    } else {
        parts.join(", ")
    }
}

/// The wound places a procedure was checked in, in words: "up to 20 mm towards the
/// ankle or the knee, up to 20 mm across", or "only its usual place".
pub fn wound_reach(site: sim_hal::Site, ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64))) -> String {
    let parts: Vec<String> = wound_axes(site)
        .iter()
        .zip([(x0, x1), (y0, y1)])
        .filter_map(|(a, (lo, hi))| {
            let ways: Vec<String> = [(-lo, a.minus), (hi, a.plus)]
                .iter()
                .filter(|(d, _)| *d >= 0.5)
                .map(|(d, way)| format!("{d:.0} mm {way}"))
                .collect();
            (!ways.is_empty()).then(|| format!("up to {}", ways.join(" or ")))
        })
        .collect();
    if parts.is_empty() {
        "only its usual place".into()
    } else {
        parts.join("; ")
    }
}
