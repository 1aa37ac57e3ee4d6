//! The console in a real browser: Debian's headless Chromium driven through its
//! chromedriver (W3C WebDriver). Where either is missing the tests say so loudly and
//! pass, so `cargo test --workspace` passes on a bare machine; `.ci/run` installs both.
//! With `REDRESS_SCREENSHOTS=1` each page is saved as a PNG in `screenshots/` beside this
//! file (the ones kept in the repository).

use std::net::TcpListener;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use fantoccini::{Client, ClientBuilder, Locator};

use super::server::{
    LEG_FORM, PASSWORD, Server, USER, add_patient, approve_gates, csrf, login, request,
};

/// The admin of the whole-flow test, who reads the tree and the audit log afterwards.
const ADMIN: &str = "ada";

const CHROMIUM: &str = "/usr/bin/chromium";
/// The board's value of the strips' loop index (trees/strips.ron): which strip runs.
const SLOT: &str = r#"tr[data-key="strips#1/slot"] .value"#;
const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// chromedriver on a free port, and the browser session it drives.
struct Browser {
    driver: Child,
    client: Client,
    _profile: tempfile::TempDir,
}

impl Browser {
    /// End the browser session (chromedriver quits Chromium with it; killing chromedriver
    /// alone would leave Chromium running).
    async fn quit(&self) {
        let _ = self.client.clone().close().await;
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

/// Whether Chromium and chromedriver are here; if not, say so loudly.
fn browser_here(test: &str) -> bool {
    let here = Path::new(CHROMIUM).exists() && Path::new(CHROMEDRIVER).exists();
    if !here {
        eprintln!(
            "\n!!! SKIPPED {test}: no {CHROMIUM} or {CHROMEDRIVER} (apt-get install chromium chromium-driver) !!!\n"
        );
    }
    here
}

async fn browser() -> Browser {
    let port = TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
        .port();
    let driver = Command::new(CHROMEDRIVER)
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver starts");
    let profile = tempfile::tempdir().expect("a profile dir");
    let args = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1200,1000",
    ]
    .iter()
    .map(|a| a.to_string())
    .chain([format!("--user-data-dir={}", profile.path().display())])
    .collect::<Vec<_>>();
    let mut caps = serde_json::Map::new();
    caps.insert(
        "goog:chromeOptions".into(),
        serde_json::json!({ "binary": CHROMIUM, "args": args }),
    );
    let deadline = Instant::now() + Duration::from_secs(20);
    let client = loop {
        let c = ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
            .capabilities(caps.clone())
            .connect(&format!("http://127.0.0.1:{port}"))
            .await;
        match c {
            Ok(c) => break c,
            Err(e) if Instant::now() > deadline => panic!("no browser session: {e}"),
            Err(_) => tokio::time::sleep(Duration::from_millis(200)).await,
        }
    };
    Browser {
        driver,
        client,
        _profile: profile,
    }
}

fn screenshots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cli/console/screenshots")
}

/// Save the page as `name.png` when asked to (REDRESS_SCREENSHOTS=1).
async fn shot(c: &Client, name: &str) {
    if std::env::var_os("REDRESS_SCREENSHOTS").is_none() {
        return;
    }
    let png = c.screenshot().await.expect("a screenshot");
    std::fs::create_dir_all(screenshots()).expect("the folder");
    std::fs::write(screenshots().join(format!("{name}.png")), png).expect("written");
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a runtime")
}

async fn text(c: &Client, css: &str) -> String {
    c.find(Locator::Css(css))
        .await
        .expect(css)
        .text()
        .await
        .unwrap_or_default()
}

/// Wait until element `css`'s text satisfies `ok` (polling, at most `secs`).
async fn wait_text(c: &Client, css: &str, secs: u64, ok: impl Fn(&str) -> bool) -> String {
    let deadline = Instant::now() + Duration::from_secs(secs);
    loop {
        if let Ok(e) = c.find(Locator::Css(css)).await
            && let Ok(t) = e.text().await
            && ok(&t)
        {
            return t;
        }
        assert!(Instant::now() < deadline, "{css} never got there");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

/// Type `text` into the field with id `id`.
async fn type_into(c: &Client, id: &str, text: &str) {
    c.find(Locator::Id(id))
        .await
        .unwrap_or_else(|e| panic!("field #{id}: {e}"))
        .send_keys(text)
        .await
        .unwrap_or_else(|e| panic!("typing into #{id}: {e}"));
}

/// Click the element `at` finds.
async fn click(c: &Client, at: Locator<'_>) {
    let what = format!("{at:?}");
    c.find(at)
        .await
        .unwrap_or_else(|e| panic!("{what}: {e}"))
        .click()
        .await
        .unwrap_or_else(|e| panic!("clicking {what}: {e}"));
}

async fn log_in(c: &Client, s: &Server) {
    log_in_as(c, s, USER).await;
}

async fn log_in_as(c: &Client, s: &Server, name: &str) {
    c.goto(&format!("http://{}/login", s.addr))
        .await
        .expect("login page");
    type_into(c, "name", name).await;
    type_into(c, "password", PASSWORD).await;
    click(c, Locator::Id("login")).await;
    wait_text(c, "h1", 10, |t| t == "Patients").await;
}

/// Add patient `id`, choose the leg, preview its strips and start it, ticking the
/// checklist.
async fn start_leg(c: &Client, id: &str, screens: bool) {
    type_into(c, "pseudonym", id).await;
    click(c, Locator::Id("add-patient")).await;
    wait_text(c, "h1", 10, |t| t.contains(id)).await;
    // Another site on the body picture: the form takes its words and values, and back.
    let value = async |id: &str| {
        let e = c.find(Locator::Id(id)).await.expect("the field");
        e.prop("value")
            .await
            .expect("its value")
            .unwrap_or_default()
    };
    click(c, Locator::Css("#body .site[data-site=hip] circle")).await;
    assert_eq!(
        text(c, "#wound_x_label").await,
        "Along the body (mm, + away from the robots)"
    );
    assert_eq!(value("strips").await, "4", "the hip's four strips");
    click(c, Locator::Css("#body .site[data-site=leg] circle")).await;
    assert_eq!(
        text(c, "#wound_x_label").await,
        "Along the leg (mm, + towards the knee)"
    );
    assert_eq!(
        (value("strips").await, value("pattern").await),
        ("2".into(), "parallel".into())
    );
    if screens {
        shot(c, "3-patient-and-new-run").await;
        // The form below the body picture: the wound, the dressing, the preview button.
        c.execute(
            "document.getElementById('wound_mm').closest('fieldset').scrollIntoView()",
            vec![],
        )
        .await
        .expect("scrolled");
        shot(c, "3a-new-run-form").await;
    }
    click(c, Locator::Id("preview-plan")).await;
    wait_text(c, "h1", 30, |t| t.starts_with("Preview")).await;
    // The leg's two parallel strips, drawn from the planner, each with its reach.
    let strips = c
        .find_all(Locator::Css("#preview .strip polyline"))
        .await
        .expect("strips");
    assert_eq!(strips.len(), 2, "both planned strips are drawn");
    for strip in &strips {
        let points = strip
            .attr("points")
            .await
            .expect("points")
            .unwrap_or_default();
        assert!(
            points.split(' ').count() > 10,
            "a strip follows the skin: {points}"
        );
    }
    let reach = text(c, "#reach").await;
    assert!(
        reach.contains("Strip 1: both arms reach it") && reach.contains("Strip 2"),
        "{reach}"
    );
    if screens {
        shot(c, "3b-preview").await;
    }
    for b in ["check_pad", "check_tape", "check_patient"] {
        c.find(Locator::Id(b))
            .await
            .expect(b)
            .click()
            .await
            .expect("ticked");
    }
    click(c, Locator::Id("start")).await;
    wait_text(c, "#state", 20, |t| t == "running" || t == "waiting").await;
}

/// Approve the gate whose question contains `about`.
async fn approve(c: &Client, about: &str) {
    wait_text(c, "#question-text", 120, |t| t.contains(about)).await;
    click(c, Locator::Id("approve")).await;
    wait_text(c, "#state", 30, |t| t == "running").await;
}

#[test]
fn browser_whole_flow_login_patient_leg_checklist_start_gates_report() {
    if !browser_here("browser_whole_flow") {
        return;
    }
    let _alone = crate::one_browser();
    let s = Server::with_users("100", &[(USER, "clinician"), (ADMIN, "admin")]);
    let started = Instant::now();
    runtime().block_on(async {
        let b = browser().await;
        let c = &b.client;
        c.goto(&format!("http://{}/login", s.addr))
            .await
            .expect("login");
        shot(c, "1-login").await;
        log_in(c, &s).await;
        shot(c, "2-patients").await;
        start_leg(c, "P-100", true).await;
        wait_text(c, "#question-text", 120, |t| t.contains("Peel")).await;
        shot(c, "4-live-at-a-gate").await;
        approve(c, "Peel").await;
        approve(c, "strips").await;
        shot(c, "5-live-running").await;
        let outcome = wait_text(c, "#outcome", 300, |t| !t.is_empty()).await;
        assert!(outcome.contains("completed"), "{outcome}");
        click(c, Locator::Id("report-link")).await;
        let headline = wait_text(c, "#headline", 10, |t| !t.is_empty()).await;
        assert!(headline.contains("completed"), "{headline}");
        assert!(text(c, "table").await.contains("Highest force on the skin"));
        shot(c, "6-report").await;
        // An admin reads the run's tree as recorded, then the audit log.
        click(c, Locator::Css("header form button")).await;
        wait_text(c, "h1", 10, |t| t == "Log in").await;
        log_in_as(c, &s, ADMIN).await;
        c.goto(&format!("http://{}/runs/1/designer", s.addr))
            .await
            .expect("the designer view");
        wait_text(c, "h1", 10, |t| t.starts_with("Designer view")).await;
        let done = c
            .find_all(Locator::Css("#tree .node.st-s"))
            .await
            .expect("nodes");
        assert!(done.len() > 10, "succeeded nodes drawn: {}", done.len());
        assert!(text(c, "#board").await.contains("strips#1/coverage"));
        assert_eq!(text(c, SLOT).await, "1", "the second strip was the last");
        // Back to the second strip's placement with the slider's page.
        c.goto(&format!("http://{}/runs/1/designer?t=180", s.addr))
            .await
            .expect("the replay at 180 s");
        let running = c
            .find_all(Locator::Css("#tree .node.st-R"))
            .await
            .expect("nodes");
        assert!(!running.is_empty(), "nodes run 180 s in");
        assert_eq!(
            text(c, SLOT).await,
            "1",
            "the second strip is placed 180 s in"
        );
        shot(c, "9-designer-replay").await;
        click(c, Locator::Id("audit-link")).await;
        wait_text(c, "h1", 10, |t| t == "Audit log").await;
        let log = text(c, "#audit").await;
        assert!(log.contains("start") && log.contains("confirm"), "{log}");
        shot(c, "10-audit").await;
        b.quit().await;
    });
    println!(
        "browser whole flow: {:.1} s",
        started.elapsed().as_secs_f64()
    );
}

#[test]
fn browser_stop_mid_motion_runs_the_safe_abort_and_keeps_the_record() {
    if !browser_here("browser_stop_mid_motion") {
        return;
    }
    let _alone = crate::one_browser();
    let s = Server::start("100");
    let started = Instant::now();
    runtime().block_on(async {
        let b = browser().await;
        let c = &b.client;
        log_in(c, &s).await;
        start_leg(c, "P-200", false).await;
        approve(c, "Peel").await;
        // The peel is under way: not at a gate.
        wait_text(c, "#activity", 60, |t| t.contains("Peeling")).await;
        click(c, Locator::Id("stop")).await;
        let outcome = wait_text(c, "#outcome", 60, |t| !t.is_empty()).await;
        assert!(outcome.contains("Stopped by the operator"), "{outcome}");
        shot(c, "7-live-stopped").await;
        click(c, Locator::Id("report-link")).await;
        let left = wait_text(c, "#left-in", 10, |t| !t.is_empty()).await;
        assert!(
            left.contains("backed off") || left.contains("holding"),
            "{left}"
        );
        shot(c, "8-report-after-stop").await;
        b.quit().await;
    });
    let recordings = std::fs::read_dir(s.data.path().join("recordings")).expect("recordings");
    assert_eq!(recordings.count(), 1, "the stopped run is recorded");
    println!("browser stop: {:.1} s", started.elapsed().as_secs_f64());
}

#[test]
fn browser_pages_refuse_access_without_a_login() {
    if !browser_here("browser_refuses_without_login") {
        return;
    }
    let _alone = crate::one_browser();
    let s = Server::start("100");
    runtime().block_on(async {
        let b = browser().await;
        let c = &b.client;
        for page in ["/patients", "/patients/1", "/runs/1/report"] {
            c.goto(&format!("http://{}{page}", s.addr))
                .await
                .expect("goes");
            let url = c.current_url().await.expect("a url");
            assert_eq!(url.path(), "/login", "{page} sent to the login");
            assert_eq!(text(c, "h1").await, "Log in");
        }
        b.quit().await;
    });
}

#[test]
fn browser_designer_view_recolours_the_tree_live_and_offers_the_replay_at_the_end() {
    if !browser_here("browser_designer_live") {
        return;
    }
    let _alone = crate::one_browser();
    let s = Server::with_users("100", &[(USER, "clinician"), ("dan", "designer")]);
    let started = Instant::now();
    // The clinician starts the leg over HTTP; the designer watches in the browser.
    let ana = login(&s.addr);
    let token = csrf(&request(&s.addr, "GET", "/patients", Some(&ana), None).body);
    add_patient(&s.addr, &ana, &token, "P-300");
    let r = request(
        &s.addr,
        "POST",
        "/patients/1/runs",
        Some(&ana),
        Some(&format!(
            "csrf={token}&{LEG_FORM}&check_pad=on&check_tape=on&check_patient=on"
        )),
    );
    assert_eq!(r.status, 303, "{}", r.body);
    runtime().block_on(async {
        let b = browser().await;
        let c = &b.client;
        log_in_as(c, &s, "dan").await;
        c.goto(&format!("http://{}/runs/1/designer", s.addr))
            .await
            .expect("the live designer view");
        wait_text(c, "#state", 20, |t| t == "waiting").await;
        // At the peel's gate: the nodes on the way to it run, the strips have not run.
        let count = async |css: &str| c.find_all(Locator::Css(css)).await.map_or(0, |v| v.len());
        assert!(
            count("#tree .node.st-R").await > 0,
            "running nodes coloured"
        );
        let never_at_gate = count("#tree .node.st-i").await;
        shot(c, "11-designer-live").await;
        approve_gates(&s.addr, &ana, &token, 1, 2);
        let board = wait_text(c, "#board", 300, |t| t.contains("strips#1/coverage")).await;
        assert!(board.contains("strips#1/slot"), "{board}");
        wait_text(c, "#state", 30, |t| t == "finished").await;
        let finished = c.find(Locator::Id("finished")).await.expect("the end note");
        assert!(
            finished.is_displayed().await.unwrap_or(false),
            "the replay is offered"
        );
        let never_at_end = count("#tree .node.st-i").await;
        assert!(
            never_at_end < never_at_gate,
            "the script recoloured the nodes that ran since: {never_at_gate} → {never_at_end}"
        );
        b.quit().await;
    });
    println!(
        "browser designer live: {:.1} s",
        started.elapsed().as_secs_f64()
    );
}
