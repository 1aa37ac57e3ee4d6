//! `redress serve --hal FILE`: a bad file refused at startup as `redress run --hal`
//! refuses it; a `backend: Sim` file runs the simulator; a `backend: Real` one whose
//! devices do not answer refuses each run in words, and the server goes on. Every page
//! says which robot runs act on.

use std::time::{Duration, Instant};

use std::process::{Command, Output, Stdio};

use super::server::{LEG_FORM, Server, add_patient, approve_gates, csrf, finished, login, request};
use crate::common::{all, code, redress, stderr, stdout};

/// `redress serve ARGS` on a free port, which must exit by itself within 60 s (a server
/// that started listening instead is killed, and the test fails).
fn serve_exits(args: &[&str]) -> Output {
    let data = tempfile::tempdir().expect("a temp dir");
    let mut child = Command::new(env!("CARGO_BIN_EXE_redress"))
        .args(["serve", "--addr", "127.0.0.1:0", "--data"])
        .arg(data.path())
        .args(args)
        .env("NO_COLOR", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("redress serve runs");
    let deadline = Instant::now() + Duration::from_secs(60);
    while child.try_wait().expect("waits").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            let o = child.wait_with_output().expect("ends");
            panic!("serve did not exit: {}", all(&o));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().expect("ends")
}

const TICKED: &str = "check_pad=on&check_tape=on&check_patient=on";

/// The line of `text` that holds `needle`, for comparing two commands' messages.
fn line_with<'a>(text: &'a str, needle: &str) -> &'a str {
    text.lines()
        .find(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no line with {needle:?} in:\n{text}"))
}

#[test]
fn a_malformed_hal_file_stops_serve_at_startup_with_its_place_and_exit_code_2() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let hal = dir.path().join("lab.ron");
    // The comma after the address is missing.
    std::fs::write(
        &hal,
        "HalConfig(\n  backend: Real,\n  hand: Some(Rh56Modbus(address: \"127.0.0.1:1\" id: 1)),\n)\n",
    )
    .expect("written");
    let hal = hal.to_str().expect("utf-8");
    let o = serve_exits(&["--hal", hal]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        !stdout(&o).contains("http://"),
        "it never listened: {}",
        all(&o)
    );
    let err = stderr(&o);
    let located = line_with(&err, "lab.ron:3:");
    assert!(located.starts_with("error: "), "{err}");
    // The same message, rendered the same, as `redress run --hal` gives for the file.
    let run = redress(&["run", "trees/examples/sensors_check.ron", "--hal", hal]);
    assert_eq!(code(&run), 2, "{}", all(&run));
    assert_eq!(line_with(&stderr(&run), "lab.ron:3:"), located);

    // A file that parses but cannot work is located too.
    std::fs::write(
        dir.path().join("lab.ron"),
        "HalConfig(\n  backend: Real,\n  hand: Some(Rh56Serial(port: \"/dev/ttyUSB0\", baud: 9600, id: 1)),\n)\n",
    )
    .expect("written");
    let o = serve_exits(&["--hal", hal]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        line_with(&stderr(&o), "lab.ron:3:").contains("baud 9600"),
        "{}",
        all(&o)
    );
}

#[test]
fn a_real_robot_is_not_paced_by_speed() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let hal = dir.path().join("lab.ron");
    std::fs::write(
        &hal,
        "HalConfig(backend: Real, hand: Some(Rh56Modbus(address: \"127.0.0.1:1\", id: 1)))",
    )
    .expect("written");
    let o = serve_exits(&["--hal", hal.to_str().expect("utf-8"), "--speed", "100"]);
    assert_eq!(code(&o), 2, "{}", all(&o));
    assert!(
        stderr(&o).contains("--speed is for the simulator"),
        "{}",
        all(&o)
    );
}

#[test]
fn without_hal_every_page_says_the_simulator_runs_the_robot() {
    let s = Server::start("100");
    let cookie = login(&s.addr);
    let page = request(&s.addr, "GET", "/patients", Some(&cookie), None).body;
    assert!(
        page.contains(r#"<span class="robot sim" id="robot""#)
            && page.contains(">Simulator</span>"),
        "{page}"
    );
}

#[test]
fn a_simulator_hal_file_runs_the_procedure_in_the_simulator_to_the_end() {
    let s = Server::with_hal("HalConfig(backend: Sim)\n", &["--speed", "1000"]);
    let cookie = login(&s.addr);
    let page = request(&s.addr, "GET", "/patients", Some(&cookie), None).body;
    let token = csrf(&page);
    assert!(
        page.contains(r#"class="robot sim""#)
            && page.contains("Simulator (")
            && page.contains("hal.ron)"),
        "the header names the simulator and its file: {page}"
    );
    add_patient(&s.addr, &cookie, &token, "P1");
    let preview = request(
        &s.addr,
        "GET",
        &format!("/patients/1/preview?{LEG_FORM}"),
        Some(&cookie),
        None,
    );
    assert_eq!(preview.status, 200, "{}", preview.body);
    assert!(
        preview.body.contains("Runs in the simulator (") && preview.body.contains("no arm moves"),
        "{}",
        preview.body
    );
    let r = request(
        &s.addr,
        "POST",
        "/patients/1/runs",
        Some(&cookie),
        Some(&format!("csrf={token}&{LEG_FORM}&{TICKED}")),
    );
    assert_eq!(r.status, 303, "{}", r.body);
    approve_gates(&s.addr, &cookie, &token, 1, 2);
    let deadline = Instant::now() + Duration::from_secs(300);
    let report = loop {
        let r = request(&s.addr, "GET", "/runs/1/report", Some(&cookie), None).body;
        if r.contains("class=\"ok\"") || r.contains("class=\"warn\"") {
            break r;
        }
        assert!(Instant::now() < deadline, "the run never ended: {r}");
        std::thread::sleep(Duration::from_millis(300));
    };
    assert!(report.contains("completed"), "{report}");
    let recordings: Vec<_> = std::fs::read_dir(s.data.path().join("recordings"))
        .expect("recordings")
        .filter_map(Result::ok)
        .filter(|e| e.metadata().is_ok_and(|m| m.len() > 0))
        .collect();
    assert_eq!(recordings.len(), 1, "the simulated run is recorded");
}

#[test]
fn a_real_robot_whose_devices_do_not_answer_refuses_each_run_in_words_and_the_server_goes_on() {
    // Ports nothing listens on: bound for a moment to find them free, then let go.
    let ft = std::net::UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .expect("a free UDP port");
    let hand = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .expect("a free TCP port");
    let s = Server::with_hal(
        &format!(
            "HalConfig(\n  backend: Real,\n  force_torque: Some(NetFt(address: \"{ft}\", counts_per_force: 1000000.0, counts_per_torque: 1000000.0)),\n  hand: Some(Rh56Modbus(address: \"{hand}\", id: 1)),\n)\n"
        ),
        &[],
    );
    let cookie = login(&s.addr);
    let page = request(&s.addr, "GET", "/patients", Some(&cookie), None).body;
    let token = csrf(&page);
    assert!(
        page.contains(r#"class="robot real""#) && page.contains("Real robot ("),
        "the header says the arms are real: {page}"
    );
    add_patient(&s.addr, &cookie, &token, "P1");
    let preview = request(
        &s.addr,
        "GET",
        &format!("/patients/1/preview?{LEG_FORM}"),
        Some(&cookie),
        None,
    );
    assert!(
        preview
            .body
            .contains("Start moves the arms of the real robot ("),
        "{}",
        preview.body
    );
    // Twice: the first run lets go of the robot when it is refused.
    for run in 1..=2u32 {
        let r = request(
            &s.addr,
            "POST",
            "/patients/1/runs",
            Some(&cookie),
            Some(&format!("csrf={token}&{LEG_FORM}&{TICKED}")),
        );
        assert_eq!(r.status, 303, "run {run}: {}", r.body);
        assert_eq!(r.header("location"), Some(format!("/runs/{run}").as_str()));
        let live = request(&s.addr, "GET", &format!("/runs/{run}"), Some(&cookie), None);
        assert_eq!(live.status, 200, "the live page: {}", live.body);
        let last = finished(&s.addr, &cookie, run, 60);
        let outcome = last["outcome"].as_str().expect("an outcome").to_owned();
        println!("run {run}: {outcome}");
        for words in [
            "The robot was not started".to_string(),
            "checks before moving".into(),
            format!("hand ({hand}): did not open"),
            format!("force/torque sensor ({ft})"),
        ] {
            assert!(outcome.contains(&words), "{words:?} in {outcome}");
        }
        assert!(
            last["steps"]
                .as_array()
                .is_some_and(|s| s.iter().all(|s| s["status"] == "waiting")),
            "no step ran: {last}"
        );
        let report = request(
            &s.addr,
            "GET",
            &format!("/runs/{run}/report"),
            Some(&cookie),
            None,
        );
        assert_eq!(report.status, 200);
        assert!(
            report
                .body
                .contains(&format!("hand ({hand}): did not open")),
            "the report gives the reason: {}",
            report.body
        );
    }
    let history = request(&s.addr, "GET", "/patients/1", Some(&cookie), None);
    assert_eq!(history.status, 200, "the server still answers");
    assert_eq!(
        history.body.matches("The robot was not started").count(),
        2,
        "the history lists both refusals: {}",
        history.body
    );
    let recorded = std::fs::read_dir(s.data.path().join("recordings"))
        .map(|d| d.count())
        .unwrap_or(0);
    assert_eq!(recorded, 0, "nothing ran, so nothing is recorded");
}
