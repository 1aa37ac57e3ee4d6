//! Whether each configured device opens, becomes healthy and streams at its rate: every
//! device opened on its own (`hal_drivers::real::probe`), given as long as the robot's
//! own opening gives it to become healthy, then watched for a short window.
//!
//! This is real-robot code: it paces itself and measures rates by the wall clock, which
//! nothing that runs in the simulator does.

use std::thread::sleep;
use std::time::{Duration, Instant};

use hal::Health;
use hal_drivers::config::HalConfig;
use hal_drivers::real::DriverError;
use hal_drivers::real::probe::{Expected, Opened, Probed, open_each};

use super::checklist::{Item, Line};

/// How long a device may take to become healthy after it opened: what `RealHal::open`
/// allows it.
const STARTUP: Duration = Duration::from_secs(2);
/// How long each stream is watched: thousands of F/T records and tens of camera frames,
/// short enough not to hold up a run.
const WINDOW: Duration = Duration::from_millis(500);
/// How often the streams are looked at: once per control period of the 1 kHz loop.
const SAMPLE: Duration = Duration::from_millis(1);
/// The least fraction of its expected rate a stream must reach: a sensor set to a
/// lower output rate (or a link dropping half its data) is caught, the timing noise of
/// a busy computer is not.
pub const MIN_RATE_FRACTION: f64 = 0.5;

/// What the window saw of one device.
#[derive(Default)]
struct Watch {
    first_count: Option<u64>,
    last_count: Option<u64>,
    stamps: u64,
    last_stamp: Option<Duration>,
    max_age: Option<Duration>,
    unhealthy: Option<Health>,
    unhealthy_samples: u64,
    samples: u64,
}

impl Watch {
    fn sample(&mut self, d: &mut Opened) {
        self.samples += 1;
        if let Some(n) = d.updates() {
            self.first_count.get_or_insert(n);
            self.last_count = Some(n);
        }
        let now = d.now();
        if let Some(stamp) = d.newest() {
            if self.last_stamp != Some(stamp) {
                self.stamps += 1;
                self.last_stamp = Some(stamp);
            }
            let age = now.saturating_sub(stamp);
            self.max_age = Some(self.max_age.map_or(age, |m| m.max(age)));
        }
        let h = d.health();
        if !h.is_ok() {
            self.unhealthy_samples += 1;
            // The worst is the stalest, or any fault.
            let worse = match (&self.unhealthy, &h) {
                (None, _) | (Some(Health::Stale { .. }), Health::Fault(_)) => true,
                (Some(Health::Stale { age: a }), Health::Stale { age: b }) => b > a,
                _ => false,
            };
            if worse {
                self.unhealthy = Some(h);
            }
        }
    }
}

/// The two items: the devices open and are healthy; they stream at their rate.
pub fn streams(config: &HalConfig) -> Result<[Item; 2], DriverError> {
    let mut probed = open_each(config)?;
    let healthy = wait_until_healthy(&mut probed);
    let mut open_lines = Vec::new();
    for (p, after) in probed.iter().zip(&healthy) {
        let name = named(p);
        open_lines.push(match (&p.opened, after) {
            (Err(e), _) => Line::fail(format!("{name}: did not open: {}", why(e))),
            (Ok(_), Ok(t)) => Line::pass(format!("{name}: healthy {:.0} ms after opening", ms(*t))),
            (Ok(_), Err(h)) => Line::fail(format!(
                "{name}: not healthy {:.0} s after opening: {h}",
                STARTUP.as_secs_f64()
            )),
        });
    }
    let watched = watch(&mut probed, &healthy);
    let mut rate_lines = Vec::new();
    for ((p, after), w) in probed.iter().zip(&healthy).zip(&watched) {
        let name = named(p);
        let (Ok(d), Ok(_), Some((w, elapsed))) = (&p.opened, after, w) else {
            rate_lines.push(Line::fail(format!(
                "{name}: not measured: it did not open and become healthy"
            )));
            continue;
        };
        rate_lines.push(verdict(&name, d.expected(), w, *elapsed));
    }
    Ok([
        Item::new("the configured devices open and are healthy", open_lines),
        Item::new("the devices stream at their rate", rate_lines),
    ])
}

/// Poll every opened device until each is healthy or [`STARTUP`] has passed: how long
/// each took, or its last health.
fn wait_until_healthy(probed: &mut [Probed]) -> Vec<Result<Duration, Health>> {
    let start = Instant::now();
    let mut out: Vec<Option<Result<Duration, Health>>> = probed
        .iter()
        .map(|p| match &p.opened {
            Ok(_) => None,
            Err(e) => Some(Err(Health::Fault(why(e)))),
        })
        .collect();
    loop {
        let elapsed = start.elapsed();
        for (p, o) in probed.iter_mut().zip(out.iter_mut()) {
            let (Ok(d), None) = (&mut p.opened, &o) else {
                continue;
            };
            match d.health() {
                Health::Ok => *o = Some(Ok(elapsed)),
                h if elapsed >= STARTUP => *o = Some(Err(h)),
                _ => {}
            }
        }
        if out.iter().all(Option::is_some) {
            break;
        }
        sleep(Duration::from_millis(5));
    }
    out.into_iter().flatten().collect()
}

/// Watch the healthy devices together for [`WINDOW`]: what each showed, and for how long.
fn watch(
    probed: &mut [Probed],
    healthy: &[Result<Duration, Health>],
) -> Vec<Option<(Watch, Duration)>> {
    let mut watches: Vec<Option<Watch>> = healthy
        .iter()
        .map(|h| h.is_ok().then(Watch::default))
        .collect();
    if watches.iter().all(Option::is_none) {
        return watches.into_iter().map(|_| None).collect();
    }
    let start = Instant::now();
    let mut next = start;
    while start.elapsed() < WINDOW {
        for (p, w) in probed.iter_mut().zip(watches.iter_mut()) {
            if let (Ok(d), Some(w)) = (&mut p.opened, w) {
                w.sample(d);
            }
        }
        // Paced without drifting; a late sample is not followed by a burst.
        next += SAMPLE;
        let now = Instant::now();
        if next > now {
            sleep(next - now);
        } else {
            next = now;
        }
    }
    let elapsed = start.elapsed();
    watches
        .into_iter()
        .map(|w| w.map(|w| (w, elapsed)))
        .collect()
}

/// One device's line: its rate against the expected one, its data's age against the
/// deadline, and whether it stayed healthy.
fn verdict(name: &str, x: Expected, w: &Watch, elapsed: Duration) -> Line {
    let seconds = elapsed.as_secs_f64();
    let counted = match (w.first_count, w.last_count) {
        (Some(a), Some(b)) => Some(b.saturating_sub(a)),
        _ => (w.stamps > 0).then_some(w.stamps),
    };
    let rate = counted.map(|n| n as f64 / seconds);
    let mut parts = Vec::new();
    let mut passed = true;
    match (rate, x.rate) {
        (Some(r), Some(expected)) => {
            let least = expected * MIN_RATE_FRACTION;
            passed &= r >= least;
            parts.push(format!(
                "{r:.0} {}/s (expected {expected:.0}/s, at least {least:.0}/s)",
                x.unit
            ));
        }
        (Some(r), None) => parts.push(format!("{r:.0} {}/s", x.unit)),
        (None, Some(expected)) => {
            passed = false;
            parts.push(format!("no {} counted (expected {expected:.0}/s)", x.unit));
        }
        (None, None) => {}
    }
    let deadline = ms(x.deadline);
    match w.max_age {
        Some(age) if age > x.deadline => {
            passed = false;
            parts.push(format!(
                "stale: no new data for {:.1} ms (deadline {deadline:.0} ms)",
                ms(age)
            ));
        }
        Some(age) => parts.push(format!(
            "data at most {:.1} ms old (deadline {deadline:.0} ms)",
            ms(age)
        )),
        None => {}
    }
    match &w.unhealthy {
        // The data's age already says how stale it was.
        Some(Health::Stale { .. }) if w.max_age.is_some() => passed = false,
        Some(h) => {
            passed = false;
            parts.push(format!(
                "{h} in {} of {} looks (deadline {deadline:.0} ms)",
                w.unhealthy_samples, w.samples
            ));
        }
        None if w.max_age.is_none() => parts.push(format!(
            "healthy in all {} looks (deadline {deadline:.0} ms)",
            w.samples
        )),
        None => {}
    }
    Line::check(passed, format!("{name}: {}", parts.join("; ")))
}

/// The device with its address: `force/torque sensor (127.0.0.1:49152)`.
fn named(p: &Probed) -> String {
    if p.address.is_empty() {
        p.kind.name().to_string()
    } else {
        format!("{} ({})", p.kind.name(), p.address)
    }
}

/// What went wrong, without the device and address the line already names.
fn why(e: &DriverError) -> String {
    match e {
        DriverError::Device { message, .. } => message.clone(),
        other => other.to_string(),
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::*;

    fn expected(rate: Option<f64>) -> Expected {
        Expected {
            rate,
            unit: "records",
            deadline: Duration::from_millis(20),
        }
    }

    #[test]
    fn a_slow_or_stale_stream_fails_with_its_numbers_next_to_the_limits() {
        let good = Watch {
            first_count: Some(100),
            last_count: Some(3600),
            max_age: Some(Duration::from_micros(1200)),
            samples: 500,
            ..Watch::default()
        };
        let half = Duration::from_millis(500);
        let l = verdict("F/T", expected(Some(7000.0)), &good, half);
        assert!(l.passed, "{}", l.text);
        assert_eq!(
            l.text,
            "F/T: 7000 records/s (expected 7000/s, at least 3500/s); data at most 1.2 ms old (deadline 20 ms)"
        );
        let slow = Watch {
            last_count: Some(110),
            max_age: Some(Duration::from_millis(50)),
            ..good
        };
        let l = verdict("F/T", expected(Some(7000.0)), &slow, half);
        assert!(!l.passed);
        assert!(
            l.text
                .contains("20 records/s (expected 7000/s, at least 3500/s)")
                && l.text
                    .contains("stale: no new data for 50.0 ms (deadline 20 ms)"),
            "{}",
            l.text
        );
        let gripper = Watch {
            unhealthy: Some(Health::Stale {
                age: Duration::from_millis(130),
            }),
            unhealthy_samples: 3,
            samples: 500,
            ..Watch::default()
        };
        let l = verdict("gripper", expected(None), &gripper, half);
        assert!(!l.passed);
        assert!(
            l.text.contains("stale (130.0 ms old) in 3 of 500 looks"),
            "{}",
            l.text
        );
    }
}
