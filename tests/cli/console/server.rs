//! A console server for one test: its data folder, a user, the address it listens on;
//! stopped when dropped.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub const USER: &str = "ana";
pub const PASSWORD: &str = "correct-horse-7";
/// The new-run form of the catalog's leg, every field as the page fills it in.
pub const LEG_FORM: &str = "procedure=leg&pattern=parallel&strips=2&strip_length_mm=120&strip_width_mm=25&gauze_mm=50&spacing_mm=30&wound_mm=30&wound_x_mm=0&wound_y_mm=0";

/// A running `redress serve`.
pub struct Server {
    pub addr: String,
    pub data: tempfile::TempDir,
    child: Child,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Server {
    /// A server at `speed`× real time with one clinician.
    pub fn start(speed: &str) -> Server {
        Server::with_users(speed, &[(USER, "clinician")])
    }

    /// A server at `speed`× real time with these (name, role) users, all with
    /// [`PASSWORD`].
    pub fn with_users(speed: &str, users: &[(&str, &str)]) -> Server {
        let data = tempfile::tempdir().expect("a temp dir");
        Server::launch(data, users, &["--speed", speed])
    }

    /// A server with one clinician and the HAL configuration `text` (`--hal`, written to
    /// `hal.ron` beside the data folder's records), with `more` arguments.
    pub fn with_hal(text: &str, more: &[&str]) -> Server {
        let data = tempfile::tempdir().expect("a temp dir");
        let hal = data.path().join("hal.ron");
        std::fs::write(&hal, text).expect("the HAL file is written");
        let mut args = vec!["--hal", hal.to_str().expect("utf-8")];
        args.extend_from_slice(more);
        Server::launch(data, &[(USER, "clinician")], &args)
    }

    /// `redress serve` on a free port with `args`, its data in `data`, with `users`.
    fn launch(data: tempfile::TempDir, users: &[(&str, &str)], args: &[&str]) -> Server {
        let dir = data.path().to_str().expect("utf-8").to_owned();
        for (name, role) in users {
            let mut add = Command::new(env!("CARGO_BIN_EXE_redress"))
                .args([
                    "users",
                    "add",
                    name,
                    "--role",
                    role,
                    "--password-stdin",
                    "--data",
                    &dir,
                ])
                .stdin(Stdio::piped())
                .stdout(Stdio::piped())
                .spawn()
                .expect("redress users runs");
            add.stdin
                .take()
                .expect("stdin")
                .write_all(format!("{PASSWORD}\n").as_bytes())
                .expect("writes");
            assert!(add.wait().expect("ends").success(), "users add succeeds");
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_redress"))
            .args(["serve", "--addr", "127.0.0.1:0", "--data", &dir])
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("redress serve runs");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("stdout"))
            .read_line(&mut line)
            .expect("a line");
        let addr = line
            .split("http://")
            .nth(1)
            .and_then(|r| r.split('/').next())
            .unwrap_or_else(|| panic!("no address in {line:?}"))
            .to_owned();
        Server { addr, data, child }
    }
}

/// A response: status, headers (lower-case names), body.
pub struct Response {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: String,
}

impl Response {
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// One HTTP/1.1 request with `Connection: close` (the server's answers are small).
pub fn request(
    addr: &str,
    method: &str,
    path: &str,
    cookie: Option<&str>,
    form: Option<&str>,
) -> Response {
    let mut s = TcpStream::connect(addr).expect("connects");
    let body = form.unwrap_or("");
    let mut head = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n");
    if let Some(c) = cookie {
        head.push_str(&format!("Cookie: {c}\r\n"));
    }
    if form.is_some() {
        head.push_str(&format!(
            "Content-Type: application/x-www-form-urlencoded\r\nContent-Length: {}\r\n",
            body.len()
        ));
    }
    head.push_str("\r\n");
    s.write_all(head.as_bytes()).expect("writes");
    s.write_all(body.as_bytes()).expect("writes");
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    let text = String::from_utf8_lossy(&raw).into_owned();
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    let mut lines = head.lines();
    let status = lines
        .next()
        .and_then(|l| l.split(' ').nth(1))
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let headers = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_ascii_lowercase(), v.trim().to_owned()))
        .collect();
    Response {
        status,
        headers,
        body: body.to_owned(),
    }
}

/// Log in: the session cookie ("name=value").
pub fn login(addr: &str) -> String {
    login_as(addr, USER)
}

/// Log in as `name` (with [`PASSWORD`]): the session cookie.
pub fn login_as(addr: &str, name: &str) -> String {
    let r = request(
        addr,
        "POST",
        "/login",
        None,
        Some(&format!("name={name}&password={PASSWORD}")),
    );
    assert_eq!(r.status, 303, "{}", r.body);
    let c = r.header("set-cookie").expect("a cookie");
    assert!(
        c.contains("HttpOnly") && c.contains("SameSite=Strict"),
        "{c}"
    );
    c.split(';').next().expect("name=value").to_owned()
}

/// Add a patient `pseudonym` with normal skin, as `cookie`'s user with its CSRF `token`.
pub fn add_patient(addr: &str, cookie: &str, token: &str, pseudonym: &str) -> Response {
    request(
        addr,
        "POST",
        "/patients",
        Some(cookie),
        Some(&format!(
            "csrf={token}&pseudonym={pseudonym}&notes=&skin=normal"
        )),
    )
}

/// The CSRF token of a page.
pub fn csrf(page: &str) -> String {
    page.split("name=\"csrf\" content=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .expect("a csrf token")
        .to_owned()
}

/// The snapshots the run's event stream sends in 0.7 s (the first one at once).
pub fn events(addr: &str, cookie: &str, run: u32) -> Vec<serde_json::Value> {
    use std::io::{BufRead, BufReader, Write};
    let mut st = std::net::TcpStream::connect(addr).expect("connects");
    st.set_read_timeout(Some(Duration::from_millis(700)))
        .expect("timeout");
    write!(
        st,
        "GET /api/runs/{run}/events HTTP/1.1\r\nHost: {addr}\r\nCookie: {cookie}\r\n\r\n"
    )
    .expect("writes");
    let mut out = Vec::new();
    let since = Instant::now();
    for line in BufReader::new(st).lines() {
        let Ok(line) = line else { break };
        if since.elapsed() > Duration::from_millis(700) {
            break;
        }
        if let Some(d) = line.strip_prefix("data: ")
            && let Ok(v) = serde_json::from_str(d)
        {
            out.push(v);
        }
    }
    out
}

/// Approve each gate of run `run` as it comes (`gates` of them), over HTTP.
pub fn approve_gates(addr: &str, cookie: &str, token: &str, run: u32, gates: usize) {
    for _ in 0..gates {
        let deadline = Instant::now() + Duration::from_secs(120);
        let ticket = loop {
            if let Some(t) = events(addr, cookie, run)
                .last()
                .and_then(|e| e["question"]["ticket"].as_u64())
            {
                break t;
            }
            assert!(Instant::now() < deadline, "no gate of run {run} came");
        };
        let a = request(
            addr,
            "POST",
            &format!("/runs/{run}/confirm"),
            Some(cookie),
            Some(&format!("csrf={token}&ticket={ticket}&answer=approve")),
        );
        assert_eq!(a.status, 204, "{}", a.body);
    }
}

/// Press STOP on run `run`, over HTTP.
pub fn stop(addr: &str, cookie: &str, token: &str, run: u32) -> Response {
    request(
        addr,
        "POST",
        &format!("/runs/{run}/stop"),
        Some(cookie),
        Some(&format!("csrf={token}")),
    )
}

/// The last snapshot of run `run` once it has finished (a failure after `secs`).
pub fn finished(addr: &str, cookie: &str, run: u32, secs: u64) -> serde_json::Value {
    let deadline = Instant::now() + Duration::from_secs(secs);
    loop {
        let last = events(addr, cookie, run).pop().expect("a snapshot");
        if last["state"] == "finished" {
            return last;
        }
        assert!(Instant::now() < deadline, "run {run} never ended: {last}");
    }
}
