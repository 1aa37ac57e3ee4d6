//! Who may do what in the console, decided here alone and enforced by every route
//! (a refusal is a 403 page that says which roles may, and goes to the audit log).
//!
//! | | clinician | designer | admin |
//! | --- | --- | --- | --- |
//! | see patients, their history and reports | yes | yes | yes |
//! | add and edit patients | yes | — | yes |
//! | preview and start a redressing, answer its gates | yes | — | yes |
//! | Stop a run | yes | yes | yes |
//! | the designer view (live and replay) | — | yes | yes |
//! | the audit log | — | — | yes |
//!
//! Users are managed at the server's own terminal (`redress users add`), by whoever
//! holds its data folder: the browser has no page for it.

use crate::console::db::{Role, User};
use crate::console::error::HttpError;

/// What a request asks to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// See patients, their runs and reports.
    SeeRecords,
    /// Add or edit a patient.
    EditPatients,
    /// Preview and start a redressing, answer its gates.
    RunProcedures,
    /// Stop a run (a safety action: anyone watching may).
    Stop,
    /// The designer view.
    Design,
    /// The audit log.
    Audit,
}

impl Action {
    /// The action in words, after "may not".
    fn words(self) -> &'static str {
        match self {
            Action::SeeRecords => "see patients and runs",
            Action::EditPatients => "add or edit patients",
            Action::RunProcedures => "preview, start or confirm a redressing",
            Action::Stop => "stop a run",
            Action::Design => "open the designer view",
            Action::Audit => "read the audit log",
        }
    }
}

/// Whether `role` may do `action`.
pub fn may(role: Role, action: Action) -> bool {
    match action {
        Action::SeeRecords | Action::Stop => true,
        Action::EditPatients | Action::RunProcedures => role != Role::Designer,
        Action::Design => role != Role::Clinician,
        Action::Audit => role == Role::Admin,
    }
}

/// The roles that may do `action`, in words.
fn who_may(action: Action) -> String {
    let roles: Vec<&str> = [Role::Clinician, Role::Designer, Role::Admin]
        .into_iter()
        .filter(|r| may(*r, action))
        .map(Role::as_str)
        .collect();
    roles.join(" or ")
}

/// `user` may do `action`, or a 403 that says who may.
pub fn allow(user: &User, action: Action) -> Result<(), HttpError> {
    if may(user.role, action) {
        return Ok(());
    }
    Err(HttpError::forbidden(format!(
        "You are logged in as {} ({}), and a {} may not {}: that needs a {}. Ask an admin if your role should change.",
        user.name,
        user.role.as_str(),
        user.role.as_str(),
        action.words(),
        who_may(action),
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_admins_read_the_audit_log_and_designers_do_not_run_procedures() {
        assert!(may(Role::Admin, Action::Audit));
        assert!(!may(Role::Clinician, Action::Audit) && !may(Role::Designer, Action::Audit));
        assert!(!may(Role::Designer, Action::RunProcedures));
        assert!(!may(Role::Clinician, Action::Design));
        assert!(
            may(Role::Designer, Action::Stop),
            "anyone watching may stop"
        );
        assert_eq!(who_may(Action::Design), "designer or admin");
    }
}
