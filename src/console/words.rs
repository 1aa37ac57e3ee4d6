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
