//! The fake devices the tests here talk to, and a HAL configuration of them.

use std::path::PathBuf;

use hal_drivers::ati_netft::{FakeNetFt, FakeOptions, Pacing};
use hal_drivers::rh56::{FakeHand, FakeServer};

/// The tree that uses only the F/T sensor and the hand.
pub(crate) const TREE: &str = "trees/examples/sensors_check.ron";

/// A fake F/T streaming at `rate` records/s and a fake hand, and a configuration of the
/// two (the longest F/T deadline, 20 ms: the fakes share 2 cores with other tests).
pub(crate) struct Rig {
    pub(crate) ft: FakeNetFt,
    pub(crate) hand: FakeHand,
    _server: FakeServer,
    pub(crate) dir: tempfile::TempDir,
    pub(crate) config: PathBuf,
}

/// Start the fakes, the F/T at `rate` records/s, and write their configuration.
pub(crate) fn rig(rate: f64) -> Rig {
    let ft = FakeNetFt::start(FakeOptions {
        pacing: Pacing::Rate(rate),
        ..FakeOptions::default()
    })
    .unwrap();
    let hand = FakeHand::new(1);
    let server = hand.serve_modbus_tcp().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("lab.ron");
    std::fs::write(
        &config,
        format!(
            "HalConfig(\n  backend: Real,\n  force_deadline_ms: Some(20.0),\n  force_torque: Some(NetFt(address: \"{}\", counts_per_force: 1000000.0, counts_per_torque: 1000000.0)),\n  hand: Some(Rh56Modbus(address: \"{}\", id: 1)),\n)\n",
            ft.address(),
            server.local_addr().unwrap()
        ),
    )
    .unwrap();
    Rig {
        ft,
        hand,
        _server: server,
        dir,
        config,
    }
}
