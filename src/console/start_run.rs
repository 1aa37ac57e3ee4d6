//! The new-run form: its fields checked against the catalog's ranges (each error beside
//! its field) for the preview, the checklist ticked and the robot free, then the run
//! started and its history row written.

use std::collections::HashMap;

use crate::catalog::{Pattern, Procedure};
use crate::console::db::{Patient, Skin, User};
use crate::console::error::ConsoleError;
use crate::console::pages::patients::RunForm;
use crate::console::robot::ConsoleRobot;
use crate::console::runner;
use crate::console::state::AppState;
use crate::output_file::create_new_numbered;

/// The fields of the form that become parameters.
const NUMBERS: [&str; 7] = [
    "strip_length_mm",
    "strip_width_mm",
    "gauze_mm",
    "spacing_mm",
    "wound_mm",
    "wound_x_mm",
    "wound_y_mm",
];

/// Why a form did not start a run.
pub enum Refused {
    /// A field is wrong: the site and dressing form again, each error beside its field.
    Form(RunForm),
    /// The fields are right but the checklist is not all ticked: the preview again, with
    /// the procedure as checked.
    Checklist(Box<Procedure>, RunForm),
}

/// The form's procedure with its parameters (and the patient's skin preset) applied, or
/// the form back with an error beside each field at fault.
pub fn check(s: &AppState, p: &Patient, f: &HashMap<String, String>) -> Result<Procedure, RunForm> {
    let mut form = RunForm {
        values: f.clone(),
        errors: HashMap::new(),
    };
    let id = f.get("procedure").map_or("", String::as_str);
    let Some(procedure) = s.catalog.find(id) else {
        form.errors.insert(
            "procedure".into(),
            format!("choose a site: '{id}' is not in the catalog"),
        );
        return Err(form);
    };
    let mut procedure = procedure.clone();
    let mut params = procedure.parameters;
    match f.get("pattern").map(|v| Pattern::from_key(v.trim())) {
        Some(Some(p)) => params.pattern = p,
        _ => {
            form.errors.insert(
                "pattern".into(),
                "choose single, parallel or surround".into(),
            );
        }
    }
    // The count is checked with the pattern below: each pattern has its own range.
    match f.get("strips").map(|v| v.trim().parse::<u32>()) {
        Some(Ok(n)) => params.strips = n,
        _ => {
            form.errors
                .insert("strips".into(), "a whole number of strips".into());
        }
    }
    for name in NUMBERS {
        let v = match f.get(name).map(|v| v.trim().parse::<f64>()) {
            Some(Ok(v)) if v.is_finite() => v,
            _ => {
                form.errors.insert(name.into(), "a number in mm".into());
                continue;
            }
        };
        let mut one = params;
        match name {
            "strip_length_mm" => one.strip_length_mm = v,
            "strip_width_mm" => one.strip_width_mm = v,
            "gauze_mm" => one.gauze_mm = v,
            "spacing_mm" => one.spacing_mm = v,
            "wound_mm" => one.wound_mm = v,
            "wound_x_mm" => one.wound_offset_mm.0 = v,
            _ => one.wound_offset_mm.1 = v,
        }
        // Each field checked alone, so that every wrong one gets its own message.
        match procedure.check(&one) {
            Err((field, why)) if field == parameter(name) => {
                form.errors.insert(name.into(), why);
            }
            _ => params = one,
        }
    }
    if p.skin == Skin::Fragile {
        params = params.fragile_skin();
    }
    if let Err((field, why)) = procedure.check(&params) {
        let at = if field == "wound_offset_mm" {
            "wound_x_mm"
        } else {
            field
        };
        form.errors.entry(at.into()).or_insert(why);
    }
    if !form.errors.is_empty() {
        return Err(form);
    }
    procedure.parameters = params;
    Ok(procedure)
}

/// The parameter a form field sets (the wound's two coordinates set one).
fn parameter(field: &str) -> &str {
    match field {
        "wound_x_mm" | "wound_y_mm" => "wound_offset_mm",
        f => f,
    }
}

/// What the checklist lacks, in words (none when every item is ticked).
fn unticked(f: &HashMap<String, String>) -> Option<String> {
    let unticked: Vec<&str> = [
        ("check_pad", "the pad in the gripper"),
        ("check_tape", "the tape on the dispenser"),
        ("check_patient", "the patient positioned"),
    ]
    .into_iter()
    .filter(|(k, _)| f.get(*k).map(String::as_str) != Some("on"))
    .map(|(_, what)| what)
    .collect();
    (!unticked.is_empty()).then(|| format!("tick every item before Start: {}", unticked.join(", ")))
}

/// Start a run of the form's procedure on patient `p`: the new run's id, or why not.
pub fn start(
    s: &AppState,
    user: &User,
    p: &Patient,
    f: &HashMap<String, String>,
) -> Result<Result<i64, Refused>, ConsoleError> {
    let procedure = match check(s, p, f) {
        Ok(pr) => pr,
        Err(form) => return Ok(Err(Refused::Form(form))),
    };
    let claim = match unticked(f) {
        Some(why) => Err(why),
        None => s.robot.claim().ok_or_else(|| {
            "the real robot is busy with another run: Start again once that run has ended"
                .to_string()
        }),
    };
    let claim = match claim {
        Ok(c) => c,
        Err(why) => {
            let form = RunForm {
                values: f.clone(),
                errors: HashMap::from([("checklist".to_string(), why)]),
            };
            return Ok(Err(Refused::Checklist(Box::new(procedure), form)));
        }
    };
    let id = procedure.id.clone();
    let params = procedure.parameters;
    let json = serde_json::to_string(&params).map_err(crate::Error::from)?;
    let run_id = s.db.start_run(p.id, user.id, &procedure.id, &json)?;
    let wanted = s
        .data
        .join("recordings")
        .join(format!("{}-{}-run{run_id}.mcap", p.pseudonym, procedure.id));
    let recording = create_new_numbered(&wanted)
        .map_err(|e| ConsoleError::Input(format!("cannot create {}: {e}", wanted.display())))?;
    let live = runner::start(runner::Start {
        db: s.db.clone(),
        run_id,
        procedure,
        recording,
        speed: s.speed,
        robot: s.robot.clone(),
        claim,
        fragile_skin: p.skin == Skin::Fragile,
    })?;
    s.hub.insert(run_id, live);
    // The audit says which robot a run moved: the history's row has no place for it.
    let on = match &s.robot {
        ConsoleRobot::Real(r) => format!(" on the real robot ({})", r.file.display()),
        ConsoleRobot::Simulator(_) => String::new(),
    };
    s.db.audit(
        Some(&user.name),
        "start",
        &format!("run {run_id}: {id} on patient {}{on}", p.pseudonym),
    )?;
    Ok(Ok(run_id))
}
