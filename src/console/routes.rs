//! The console's routes: pages, forms and the live event stream. Every page but the
//! login needs a session; every POST needs the session's CSRF token.

use std::collections::HashMap;
use std::convert::Infallible;
use std::sync::atomic::Ordering;

use axum::Router;
use axum::extract::{DefaultBodyLimit, Form, Path, Query, State};
use axum::http::header::{CACHE_CONTROL, CONTENT_TYPE, SET_COOKIE};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{Html, IntoResponse, Redirect, Response};
use axum::routing::{get, post};
use bt_core::Answer;
use futures_util::stream::Stream;
use sim_hal::Site;

use crate::catalog::Parameters;
use crate::console::access::{Action, allow as role_allows, may};
use crate::console::assets::get as asset_named;
use crate::console::auth::{self, LoggedIn};
use crate::console::db::{Patient, RunRow, Skin};
use crate::console::error::HttpError;
use crate::console::pages::{
    audit, designer, layout::page, live, login, patients, preview, report,
};
use crate::console::plain_report::PlainReport;
use crate::console::preview::preview as plan_preview;
use crate::console::start_run::{Refused, check as check_form, start as start_a_run};
use crate::console::state::AppState;

/// Largest request body accepted (forms are small): larger ones get 413.
const BODY_LIMIT: usize = 16 * 1024;

/// A form's fields, each checked by the handler that reads it.
type Fields = HashMap<String, String>;

/// Every route of the console.
pub fn router(state: AppState) -> Router {
    Router::new()
        .route("/", get(|| async { Redirect::to("/patients") }))
        .route("/login", get(login_page).post(login_post))
        .route("/logout", post(logout))
        .route("/patients", get(patients_page).post(patients_post))
        .route("/patients/{id}", get(patient_page).post(patient_edit))
        .route("/patients/{id}/preview", get(preview_page))
        .route("/patients/{id}/runs", post(run_start))
        .route("/runs/{id}", get(run_page))
        .route("/runs/{id}/report", get(report_page))
        .route("/runs/{id}/designer", get(designer_page))
        .route("/runs/{id}/confirm", post(run_confirm))
        .route("/runs/{id}/stop", post(run_stop))
        .route("/api/runs/{id}/events", get(run_events))
        .route("/audit", get(audit_page))
        .route("/assets/{name}", get(asset))
        .fallback(|| async { HttpError::not_found("page") })
        .layer(DefaultBodyLimit::max(BODY_LIMIT))
        .with_state(state)
}

fn field<'a>(f: &'a Fields, name: &str) -> Result<&'a str, HttpError> {
    f.get(name)
        .map(String::as_str)
        .ok_or_else(|| HttpError::bad(format!("the form has no field '{name}'")))
}

/// Patient `id`, or a 404 that names it.
fn patient_or_404(s: &AppState, id: i64) -> Result<Patient, HttpError> {
    s.db.patient(id)?
        .ok_or_else(|| HttpError::not_found(format!("patient {id}")))
}

/// Run `id` of the history, or a 404 that names it.
fn run_or_404(s: &AppState, id: i64) -> Result<RunRow, HttpError> {
    s.db.run(id)?
        .ok_or_else(|| HttpError::not_found(format!("run {id}")))
}

/// `user` may do `action`, or a 403 page in plain words (the refusal audited).
fn allow(s: &AppState, user: &LoggedIn, action: Action) -> Result<(), HttpError> {
    role_allows(&user.0, action).inspect_err(|e| {
        let _ = s.db.audit(Some(&user.0.name), "denied", &e.message);
    })
}

fn csrf(user: &LoggedIn, f: &Fields) -> Result<(), HttpError> {
    auth::check_csrf(&user.0, f.get("csrf").map_or("", String::as_str))
}

async fn asset(Path(name): Path<String>) -> Response {
    match asset_named(&name) {
        Some((mime, body)) => {
            ([(CONTENT_TYPE, mime), (CACHE_CONTROL, "no-cache")], body).into_response()
        }
        None => HttpError::not_found(format!("asset '{name}'")).into_response(),
    }
}

async fn login_page() -> Html<String> {
    Html(login::login(None))
}

async fn login_post(
    State(s): State<AppState>,
    Form(f): Form<Fields>,
) -> Result<Response, HttpError> {
    let name = field(&f, "name")?;
    let password = field(&f, "password")?;
    let found = s.db.password_of(name)?;
    let Some((id, _)) = found.filter(|(_, h)| auth::verify_password(password, h)) else {
        s.db.audit(Some(name), "login.failed", "")?;
        return Ok((
            axum::http::StatusCode::UNAUTHORIZED,
            Html(login::login(Some("Unknown name or wrong password."))),
        )
            .into_response());
    };
    let token = auth::token();
    s.db.open_session(id, &token, &auth::token())?;
    s.db.audit(Some(name), "login", "")?;
    Ok((
        [(SET_COOKIE, auth::session_cookie(&token))],
        Redirect::to("/patients"),
    )
        .into_response())
}

async fn logout(
    State(s): State<AppState>,
    user: LoggedIn,
    parts: axum::http::request::Parts,
    Form(f): Form<Fields>,
) -> Result<Response, HttpError> {
    csrf(&user, &f)?;
    if let Some(t) = auth::session_token(&parts) {
        s.db.close_session(&t)?;
    }
    s.db.audit(Some(&user.0.name), "logout", "")?;
    Ok((
        [(SET_COOKIE, auth::cleared_cookie())],
        Redirect::to("/login"),
    )
        .into_response())
}

async fn patients_page(
    State(s): State<AppState>,
    user: LoggedIn,
) -> Result<Html<String>, HttpError> {
    allow(&s, &user, Action::SeeRecords)?;
    let list = s.db.patients()?;
    Ok(Html(page(
        "Patients",
        Some(&user.0),
        Some(&s.robot),
        &patients::list(&list, &user.0.csrf, None),
    )))
}

async fn patients_post(
    State(s): State<AppState>,
    user: LoggedIn,
    Form(f): Form<Fields>,
) -> Result<Response, HttpError> {
    csrf(&user, &f)?;
    allow(&s, &user, Action::EditPatients)?;
    let pseudonym = field(&f, "pseudonym")?.trim();
    let notes = f.get("notes").map_or("", String::as_str);
    let skin = Skin::parse(field(&f, "skin")?)
        .ok_or_else(|| HttpError::bad("skin must be 'normal' or 'fragile'"))?;
    let bad = if pseudonym.is_empty() || pseudonym.len() > 40 {
        Some("The pseudonymous id must be 1–40 characters.")
    } else if !pseudonym
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        Some("The pseudonymous id may hold letters, digits, '-' and '_' only (no names).")
    } else if notes.len() > 2000 {
        Some("Notes are at most 2000 characters.")
    } else {
        None
    };
    let result = match bad {
        Some(m) => Err(m.to_owned()),
        None => {
            s.db.add_patient(pseudonym, notes, skin)
                .map_err(|e| e.to_string())
        }
    };
    match result {
        Ok(id) => {
            s.db.audit(Some(&user.0.name), "patient.create", pseudonym)?;
            Ok(Redirect::to(&format!("/patients/{id}")).into_response())
        }
        Err(m) => {
            let list = s.db.patients()?;
            Ok((
                axum::http::StatusCode::BAD_REQUEST,
                Html(page(
                    "Patients",
                    Some(&user.0),
                    Some(&s.robot),
                    &patients::list(&list, &user.0.csrf, Some(&m)),
                )),
            )
                .into_response())
        }
    }
}

async fn patient_page(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
    Query(values): Query<Fields>,
) -> Result<Html<String>, HttpError> {
    allow(&s, &user, Action::SeeRecords)?;
    let p = patient_or_404(&s, id)?;
    let form = patients::RunForm {
        values,
        ..patients::RunForm::default()
    };
    Ok(Html(patient_html(&s, &user, &p, &form)?))
}

/// Patient `p`'s page with the new-run form as `form` holds it.
fn patient_html(
    s: &AppState,
    user: &LoggedIn,
    p: &Patient,
    form: &patients::RunForm,
) -> Result<String, HttpError> {
    let runs = s.db.runs_of(p.id)?;
    let body = patients::patient(p, &runs, &s.catalog, &user.0, form);
    Ok(page(
        &format!("Patient {}", p.pseudonym),
        Some(&user.0),
        Some(&s.robot),
        &body,
    ))
}

/// The preview page of `procedure` (checked) for `p`: planned on a blocking thread, as
/// planning every strip and checking its reach takes a moment.
async fn preview_html(
    s: &AppState,
    user: &LoggedIn,
    p: &Patient,
    procedure: crate::catalog::Procedure,
    form: &patients::RunForm,
) -> Result<String, HttpError> {
    let (procedure, plan) = tokio::task::spawn_blocking(move || {
        let plan = plan_preview(&procedure);
        (procedure, plan)
    })
    .await
    .map_err(|e| HttpError {
        status: axum::http::StatusCode::INTERNAL_SERVER_ERROR,
        message: format!("the preview could not be planned: {e}"),
    })?;
    let plan = plan?;
    Ok(page(
        &format!("Preview: {}", procedure.title),
        Some(&user.0),
        Some(&s.robot),
        &preview::preview(p, &procedure, &plan, form, &user.0.csrf, &s.robot),
    ))
}

async fn preview_page(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
    Query(f): Query<Fields>,
) -> Result<Response, HttpError> {
    allow(&s, &user, Action::RunProcedures)?;
    let p = patient_or_404(&s, id)?;
    match check_form(&s, &p, &f) {
        Ok(procedure) => {
            let form = patients::RunForm {
                values: f,
                ..patients::RunForm::default()
            };
            Ok(Html(preview_html(&s, &user, &p, procedure, &form).await?).into_response())
        }
        Err(form) => Ok((
            axum::http::StatusCode::BAD_REQUEST,
            Html(patient_html(&s, &user, &p, &form)?),
        )
            .into_response()),
    }
}

async fn patient_edit(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
    Form(f): Form<Fields>,
) -> Result<Response, HttpError> {
    csrf(&user, &f)?;
    allow(&s, &user, Action::EditPatients)?;
    let notes = f.get("notes").map_or("", String::as_str);
    if notes.len() > 2000 {
        return Err(HttpError::bad("notes are at most 2000 characters"));
    }
    let skin = Skin::parse(field(&f, "skin")?)
        .ok_or_else(|| HttpError::bad("skin must be 'normal' or 'fragile'"))?;
    if !s.db.edit_patient(id, notes, skin)? {
        return Err(HttpError::not_found(format!("patient {id}")));
    }
    s.db.audit(
        Some(&user.0.name),
        "patient.edit",
        &format!("patient {id}: skin {}", skin.as_str()),
    )?;
    Ok(Redirect::to(&format!("/patients/{id}")).into_response())
}

async fn run_start(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
    Form(f): Form<Fields>,
) -> Result<Response, HttpError> {
    csrf(&user, &f)?;
    allow(&s, &user, Action::RunProcedures)?;
    let p = patient_or_404(&s, id)?;
    match start_a_run(&s, &user.0, &p, &f)? {
        Ok(run) => Ok(Redirect::to(&format!("/runs/{run}")).into_response()),
        Err(Refused::Form(form)) => Ok((
            axum::http::StatusCode::BAD_REQUEST,
            Html(patient_html(&s, &user, &p, &form)?),
        )
            .into_response()),
        Err(Refused::Checklist(procedure, form)) => Ok((
            axum::http::StatusCode::BAD_REQUEST,
            Html(preview_html(&s, &user, &p, *procedure, &form).await?),
        )
            .into_response()),
    }
}

/// A link to run `id`'s designer view, for those who may open it.
fn designer_link(user: &LoggedIn, id: i64) -> String {
    if may(user.0.role, Action::Design) {
        format!(
            r#"<p class="noprint"><a href="/runs/{id}/designer" id="designer-link">Designer view: the tree and its blackboard</a></p>"#
        )
    } else {
        String::new()
    }
}

/// The live page of run `id`, with the designer link for those who may.
fn live_body(user: &LoggedIn, id: i64) -> String {
    format!("{}{}", live::live(id), designer_link(user, id))
}

async fn run_page(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
) -> Result<Response, HttpError> {
    allow(&s, &user, Action::SeeRecords)?;
    let run = run_or_404(&s, id)?;
    if s.hub.get(id).is_some() {
        return Ok(Html(page(
            &format!("Run {id}: {}", run.procedure),
            Some(&user.0),
            Some(&s.robot),
            &live_body(&user, id),
        ))
        .into_response());
    }
    Ok(Redirect::to(&format!("/runs/{id}/report")).into_response())
}

async fn designer_page(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
    Query(q): Query<Fields>,
) -> Result<Html<String>, HttpError> {
    allow(&s, &user, Action::Design)?;
    let run = run_or_404(&s, id)?;
    let t = match q.get("t").map(|v| v.trim()) {
        None | Some("") => None,
        Some(v) => Some(
            v.parse::<f64>()
                .ok()
                .filter(|t| t.is_finite() && *t >= 0.0)
                .ok_or_else(|| {
                    HttpError::bad(format!(
                        "t must be a time in seconds from the run's start (0 or more), found '{v}'"
                    ))
                })?,
        ),
    };
    let title = format!("Designer view of run {id}: {}", run.procedure);
    if let Some(live) = s.hub.get(id)
        && t.is_none()
    {
        let snap = live.tx.borrow().clone();
        if snap.state != "finished" {
            let body = designer::live(id, &live.tree, &snap.nodes, &snap.board);
            return Ok(Html(page(&title, Some(&user.0), Some(&s.robot), &body)));
        }
    }
    let path = run.recording.clone().ok_or_else(|| {
        HttpError::not_found(format!(
            "a recording of run {id} (it is still running, or it ended without one)"
        ))
    })?;
    let replays = s.replays.clone();
    let replay = tokio::task::spawn_blocking(move || replays.get(id, std::path::Path::new(&path)))
        .await
        .map_err(|e| HttpError {
            status: axum::http::StatusCode::INTERNAL_SERVER_ERROR,
            message: format!("the recording could not be read: {e}"),
        })??;
    let end = replay.duration_s();
    let t = t.unwrap_or(end);
    if t > end + 1e-6 {
        return Err(HttpError::bad(format!(
            "t must be within the run: 0–{end:.2} s, found {t}"
        )));
    }
    let moment = replay.at(t);
    let body = designer::replay(id, &replay, t, &moment);
    Ok(Html(page(&title, Some(&user.0), Some(&s.robot), &body)))
}

async fn audit_page(
    State(s): State<AppState>,
    user: LoggedIn,
    Query(q): Query<Fields>,
) -> Result<Html<String>, HttpError> {
    allow(&s, &user, Action::Audit)?;
    let total = s.db.audit_count()?;
    let pages = total.div_ceil(u64::from(audit::PER_PAGE)).max(1);
    let number = match q.get("page").map(|v| v.trim()) {
        None | Some("") => 1,
        Some(v) => v.parse::<u64>().ok().filter(|p| *p >= 1).ok_or_else(|| {
            HttpError::bad(format!("page must be a whole number from 1, found '{v}'"))
        })?,
    };
    if number > pages {
        return Err(HttpError::not_found(format!(
            "page {number} of the audit log (it has {pages})"
        )));
    }
    let rows =
        s.db.audit_page((number - 1) * u64::from(audit::PER_PAGE), audit::PER_PAGE)?;
    let body = audit::audit(&rows, number, pages, total);
    Ok(Html(page(
        "Audit log",
        Some(&user.0),
        Some(&s.robot),
        &body,
    )))
}

async fn report_page(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
) -> Result<Html<String>, HttpError> {
    allow(&s, &user, Action::SeeRecords)?;
    let run = run_or_404(&s, id)?;
    let patient =
        s.db.patient(run.patient_id)?
            .map(|p| p.pseudonym)
            .unwrap_or_default();
    let r: Option<PlainReport> = run
        .report
        .as_deref()
        .and_then(|j| serde_json::from_str(j).ok());
    let planned: Option<(Parameters, Site)> = serde_json::from_str(&run.parameters)
        .ok()
        .zip(s.catalog.find(&run.procedure).map(|p| p.site));
    Ok(Html(page(
        &format!("Report of run {id}"),
        Some(&user.0),
        Some(&s.robot),
        &format!(
            "{}{}",
            report::report(
                &run,
                &patient,
                r.as_ref(),
                planned.as_ref().map(|(p, site)| (p, *site))
            ),
            designer_link(&user, id)
        ),
    )))
}

async fn run_confirm(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
    Form(f): Form<Fields>,
) -> Result<Response, HttpError> {
    csrf(&user, &f)?;
    allow(&s, &user, Action::RunProcedures)?;
    let live = s.hub.running(id)?;
    let ticket: u64 = field(&f, "ticket")?
        .parse()
        .map_err(|_| HttpError::bad("ticket must be a whole number"))?;
    let answer = match field(&f, "answer")? {
        "approve" => Answer::Approved {
            by: user.0.name.clone(),
        },
        "refuse" => Answer::Refused {
            by: user.0.name.clone(),
            reason: f
                .get("reason")
                .cloned()
                .unwrap_or_else(|| "refused in the console".into()),
        },
        other => {
            return Err(HttpError::bad(format!(
                "answer must be 'approve' or 'refuse', found '{other}'"
            )));
        }
    };
    let what = if matches!(answer, Answer::Approved { .. }) {
        "confirm"
    } else {
        "refuse"
    };
    if !live.operator.answer_with(ticket, answer) {
        return Err(HttpError {
            status: axum::http::StatusCode::CONFLICT,
            message: "that question is no longer waiting".into(),
        });
    }
    s.db.audit(
        Some(&user.0.name),
        what,
        &format!("run {id}, question {ticket}"),
    )?;
    Ok(axum::http::StatusCode::NO_CONTENT.into_response())
}

async fn run_stop(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
    Form(f): Form<Fields>,
) -> Result<Response, HttpError> {
    csrf(&user, &f)?;
    allow(&s, &user, Action::Stop)?;
    let live = s.hub.running(id)?;
    live.stop.store(true, Ordering::Relaxed);
    s.db.audit(Some(&user.0.name), "stop", &format!("run {id}"))?;
    Ok(axum::http::StatusCode::NO_CONTENT.into_response())
}

async fn run_events(
    State(s): State<AppState>,
    user: LoggedIn,
    Path(id): Path<i64>,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, HttpError> {
    allow(&s, &user, Action::SeeRecords)?;
    let live = s.hub.running(id)?;
    let rx = live.tx.subscribe();
    // The current snapshot first, then each new one; a slow browser skips to the latest.
    let stream = futures_util::stream::unfold((rx, true), |(mut rx, first)| async move {
        if !first && rx.changed().await.is_err() {
            return None;
        }
        let snap = rx.borrow_and_update().clone();
        let data = serde_json::to_string(&snap).unwrap_or_default();
        Some((Ok(Event::default().data(data)), (rx, false)))
    });
    Ok(Sse::new(stream).keep_alive(KeepAlive::default()))
}
