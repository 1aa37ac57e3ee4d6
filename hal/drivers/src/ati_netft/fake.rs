//! A fake Net F/T on the loopback interface, for tests of the driver and of whole robots.
//!
//! It answers RDT requests like the device: a start request streams records to the
//! address and port it came from, stop ends the stream, a bias request takes the current
//! reading as the device's software bias. What it streams is deterministic (no
//! randomness): the sequence of records depends only on its options and the commands it
//! received; only their timing follows the machine's clock.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use hal::types::Wrench;

use super::protocol::{Calibration, Command, Record, Request, decode_request};

/// Behind the schedule by more than this, the machine was busy: the stream carries on at
/// its rate from now instead of sending the missed records in one burst. Sleeps on a
/// loaded virtual machine overshoot by 0.2 ms and more, several of the 143 µs periods of
/// 7000 records/s, so the margin is a time, not a number of periods.
const FAR_BEHIND: Duration = Duration::from_millis(20);

/// How fast the fake streams.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pacing {
    /// This many records per second, like the device (7000 on a Net F/T).
    Rate(f64),
    /// As fast as it can send: a burst; give it a `limit`, or it never stops.
    Unpaced,
}

/// What the fake sensor reports and how its stream misbehaves.
#[derive(Clone, Debug, PartialEq)]
pub struct FakeOptions {
    /// Scale from the wrench below to counts (what the driver must be configured with).
    pub calibration: Calibration,
    /// The wrench on the sensor.
    pub wrench: Wrench,
    /// Counts added per `rdt_sequence` to every axis: a ramp whose value shows the order.
    pub ramp: [i32; 6],
    /// Status code in every record (0: healthy).
    pub status: u32,
    /// Leave out the records whose `rdt_sequence` is a multiple of this (lost in transit).
    pub drop_every: Option<u32>,
    /// Send records in swapped pairs (2, 1, 4, 3, …): reordering in transit.
    pub swap_pairs: bool,
    /// Records per second.
    pub pacing: Pacing,
    /// End each stream after this `rdt_sequence` (as if the request had asked for so many).
    pub limit: Option<u32>,
    /// Start silent: streams are set up but nothing is sent until [`FakeNetFt::resume`].
    pub silent: bool,
}

impl Default for FakeOptions {
    /// An Axia80-like sensor (10^6 counts per N and per N·m), unloaded, 1000 records/s.
    fn default() -> Self {
        FakeOptions {
            calibration: Calibration {
                counts_per_force: 1e6,
                counts_per_torque: 1e6,
            },
            wrench: Wrench::default(),
            ramp: [0; 6],
            status: 0,
            drop_every: None,
            swap_pairs: false,
            pacing: Pacing::Rate(1000.0),
            limit: None,
            silent: false,
        }
    }
}

/// A fake sensor on 127.0.0.1, on an ephemeral port; stopped when dropped.
pub struct FakeNetFt {
    address: SocketAddr,
    socket: UdpSocket,
    shared: Arc<Shared>,
    threads: Vec<JoinHandle<()>>,
}

impl FakeNetFt {
    /// Start a fake sensor; point the driver's `address` at [`FakeNetFt::address`].
    pub fn start(options: FakeOptions) -> io::Result<FakeNetFt> {
        let socket = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0))?;
        let address = socket.local_addr()?;
        // The listener wakes up this often to see whether the fake is being dropped.
        socket.set_read_timeout(Some(Duration::from_millis(10)))?;
        let sender = socket.try_clone()?;
        let raw = socket.try_clone()?;
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                options,
                stream: None,
                bias: [0; 6],
                ft_sequence: 0,
                requests: Vec::new(),
                bad_requests: 0,
                sent: 0,
            }),
            wake: Condvar::new(),
            stop: AtomicBool::new(false),
        });
        let listener = {
            let shared = Arc::clone(&shared);
            thread::Builder::new()
                .name("fake-netft-listen".into())
                .spawn(move || listen(&socket, &shared))?
        };
        let streamer = {
            let shared = Arc::clone(&shared);
            thread::Builder::new()
                .name("fake-netft-stream".into())
                .spawn(move || stream(&sender, &shared))?
        };
        Ok(FakeNetFt {
            address,
            socket: raw,
            shared,
            threads: vec![listener, streamer],
        })
    }

    /// Where the fake listens for requests.
    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// Report this wrench from the next record on.
    pub fn set_wrench(&self, wrench: Wrench) {
        self.shared.lock().options.wrench = wrench;
    }

    /// Report this status code from the next record on.
    pub fn set_status(&self, status: u32) {
        self.shared.lock().options.status = status;
    }

    /// Leave out every k-th record from now on (`None`: send all).
    pub fn set_drop_every(&self, k: Option<u32>) {
        self.shared.lock().options.drop_every = k;
    }

    /// Swap pairs of records from now on, or stop swapping.
    pub fn set_swap_pairs(&self, swap: bool) {
        self.shared.lock().options.swap_pairs = swap;
    }

    /// Stop sending (the stream pauses); returns the records sent so far. Nothing is
    /// sent after this returns, until [`FakeNetFt::resume`].
    pub fn go_silent(&self) -> u64 {
        let mut st = self.shared.lock();
        st.options.silent = true;
        st.sent
    }

    /// Carry on streaming where the stream paused.
    pub fn resume(&self) {
        self.shared.lock().options.silent = false;
        self.shared.wake.notify_all();
    }

    /// Records sent so far, over all streams.
    pub fn sent(&self) -> u64 {
        self.shared.lock().sent
    }

    /// Whether a stream is running (started and not stopped or finished).
    pub fn streaming(&self) -> bool {
        self.shared.lock().stream.is_some()
    }

    /// Every valid request received, oldest first.
    pub fn requests(&self) -> Vec<Request> {
        self.shared.lock().requests.clone()
    }

    /// Set-software-bias requests (0x0042) received.
    pub fn bias_commands(&self) -> usize {
        let st = self.shared.lock();
        let bias = |r: &&Request| r.command == Command::SetSoftwareBias;
        st.requests.iter().filter(bias).count()
    }

    /// Send the running stream's next `n` records now, as fast as possible, from the
    /// caller's thread (silent or not: this is the test driving the stream by hand);
    /// returns how many went out (fewer when dropped, or when the stream ends).
    pub fn send_now(&self, n: u32) -> u64 {
        let mut st = self.shared.lock();
        let before = st.sent;
        for _ in 0..n {
            if st.stream.is_none() {
                break;
            }
            step(&self.socket, &mut st, false);
        }
        st.sent - before
    }

    /// Send arbitrary bytes to the running stream's requester (a corrupt datagram);
    /// `false` when no stream is running.
    pub fn send_raw(&self, bytes: &[u8]) -> io::Result<bool> {
        let st = self.shared.lock();
        let Some(stream) = &st.stream else {
            return Ok(false);
        };
        self.socket.send_to(bytes, stream.target)?;
        Ok(true)
    }

    /// Datagrams received that were not valid requests.
    pub fn bad_requests(&self) -> u64 {
        self.shared.lock().bad_requests
    }
}

impl Drop for FakeNetFt {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::Release);
        self.shared.wake.notify_all();
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

struct Shared {
    state: Mutex<State>,
    wake: Condvar,
    stop: AtomicBool,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

struct State {
    options: FakeOptions,
    stream: Option<Stream>,
    /// The device's software bias, in counts.
    bias: [i32; 6],
    /// The device's sample counter: runs across streams, like the real one.
    ft_sequence: u32,
    requests: Vec<Request>,
    bad_requests: u64,
    sent: u64,
}

/// One RDT stream to one requester.
struct Stream {
    target: SocketAddr,
    /// The next record's `rdt_sequence` (streams start at 1).
    next: u32,
    /// The last `rdt_sequence` to send, if the stream is finite.
    last: Option<u32>,
    /// With `swap_pairs`, the first record of a pair, sent after the second.
    held: Option<Record>,
    /// When the next record is due, with `Pacing::Rate`.
    due: Instant,
}

impl State {
    /// The counts the device measures for record `seq`, before its bias.
    fn unbiased(&self, seq: u32) -> [i32; 6] {
        let base = self.options.calibration.counts(&self.options.wrench);
        // Wrapping: a long ramp must not panic in a debug build.
        std::array::from_fn(|i| base[i].wrapping_add(self.options.ramp[i].wrapping_mul(seq as i32)))
    }

    fn handle(&mut self, request: Request, from: SocketAddr) {
        self.requests.push(request);
        match request.command {
            Command::Stop => self.stream = None,
            Command::StartRealTime | Command::StartBuffered | Command::StartMultiUnit => {
                // A new request takes precedence over the running stream and restarts
                // its numbering (the device's rule); this fake sends one record per
                // datagram in every mode.
                self.stream = Some(Stream {
                    target: from,
                    next: 1,
                    last: (request.count > 0).then_some(request.count),
                    held: None,
                    due: Instant::now(),
                });
            }
            Command::SetSoftwareBias => {
                let next = self.stream.as_ref().map_or(1, |s| s.next);
                self.bias = self.unbiased(next);
            }
            Command::ResetThresholdLatch => {}
        }
    }
}

fn listen(socket: &UdpSocket, shared: &Shared) {
    let mut buf = [0u8; 64];
    while !shared.stop.load(Ordering::Acquire) {
        // Errors are timeouts (to check `stop`) and ICMP errors for records sent to a
        // driver that has gone: neither ends the fake.
        if let Ok((n, from)) = socket.recv_from(&mut buf) {
            let mut st = shared.lock();
            match decode_request(&buf[..n]) {
                Ok(request) => st.handle(request, from),
                Err(_) => st.bad_requests += 1,
            }
            drop(st);
            shared.wake.notify_all();
        }
    }
}

/// What the streamer does next.
enum Step {
    /// Nothing to send: wait for a request or a change.
    Wait,
    /// Wait until the next record is due.
    Sleep(Duration),
    /// A record went out (or was left out): go on.
    Sent,
}

fn stream(socket: &UdpSocket, shared: &Shared) {
    let mut st = shared.lock();
    while !shared.stop.load(Ordering::Acquire) {
        let step = if st.options.silent {
            Step::Wait
        } else {
            step(socket, &mut st, true)
        };
        match step {
            Step::Wait => {
                // Bounded, so that even a missed notification costs 20 ms, not a hang.
                st = match shared.wake.wait_timeout(st, Duration::from_millis(20)) {
                    Ok((st, _)) => st,
                    Err(poisoned) => poisoned.into_inner().0,
                };
            }
            Step::Sleep(d) => {
                drop(st);
                thread::sleep(d);
                st = shared.lock();
            }
            Step::Sent => {
                // Let the listener and the test's setters in between records.
                drop(st);
                st = shared.lock();
            }
        }
    }
}

/// Send the next record if one is due (`paced`) or at once. The caller holds the lock
/// while records are sent, so that once [`FakeNetFt::go_silent`] returns nothing more
/// goes out.
fn step(socket: &UdpSocket, st: &mut State, paced: bool) -> Step {
    let pacing = if paced {
        st.options.pacing
    } else {
        Pacing::Unpaced
    };
    let limit = st.options.limit;
    let Some(stream) = st.stream.as_mut() else {
        return Step::Wait;
    };
    let now = Instant::now();
    if let Pacing::Rate(hz) = pacing {
        if now < stream.due {
            return Step::Sleep(stream.due - now);
        }
        let period = Duration::from_secs_f64(1.0 / hz.max(1e-3));
        stream.due += period;
        if now.saturating_duration_since(stream.due) > FAR_BEHIND {
            stream.due = now + period;
        }
    }
    let seq = stream.next;
    let last = match (stream.last, limit) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    let target = stream.target;
    if last.is_some_and(|last| seq > last) {
        // The stream is over: a held record still goes out, then nothing more.
        if let Some(held) = stream.held.take() {
            st.sent += u64::from(socket.send_to(&held.encode(), target).is_ok());
        }
        st.stream = None;
        return Step::Sent;
    }
    stream.next = seq.wrapping_add(1);
    let unbiased = st.unbiased(seq);
    let counts = std::array::from_fn(|i| unbiased[i].wrapping_sub(st.bias[i]));
    let record = Record {
        rdt_sequence: seq,
        ft_sequence: st.ft_sequence,
        status: st.options.status,
        counts,
    };
    st.ft_sequence = st.ft_sequence.wrapping_add(1);
    let lost_in_transit = |k: u32| k > 0 && seq.is_multiple_of(k);
    if st.options.drop_every.is_some_and(lost_in_transit) {
        return Step::Sent;
    }
    let swap = st.options.swap_pairs;
    let Some(stream) = st.stream.as_mut() else {
        return Step::Sent;
    };
    let out: Vec<Record> = match (swap, stream.held.take()) {
        (_, Some(first)) => vec![record, first],
        (true, None) => {
            stream.held = Some(record);
            Vec::new()
        }
        (false, None) => vec![record],
    };
    for r in out {
        st.sent += u64::from(socket.send_to(&r.encode(), target).is_ok());
    }
    Step::Sent
}
