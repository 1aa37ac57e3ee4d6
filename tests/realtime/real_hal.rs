//! The same tree against the simulator and against the real-robot drivers talking to fake
//! devices (an ATI Net F/T and an RH56 hand over Modbus-TCP on loopback), through
//! `redress run --hal FILE`; and HAL configuration errors.

use crate::common::{all, redress};

use crate::rig::{TREE, rig};

#[test]
fn the_sensor_check_runs_unchanged_on_the_simulator_and_on_the_drivers() {
    let _alone = crate::alone();
    let sim = redress(&["run", TREE, "-q"]);
    assert_eq!(sim.status.code(), Some(0), "{}", all(&sim));

    // The Axia80 streams at 7 kHz; the configuration allows the longest F/T deadline.
    let rig = rig(7000.0);
    let real = crate::until_it_passes(&["run", TREE, "-q", "--hal", rig.config.to_str().unwrap()]);
    assert_eq!(real.status.code(), Some(0), "{}", all(&real));
    let out = String::from_utf8_lossy(&real.stdout);
    assert!(
        out.contains("robot: real") && out.contains("result: Success"),
        "{out}"
    );
    // The pinch reached the fake hand, which ended open again.
    assert_eq!(rig.hand.angle_targets(), [1000; 6]);
    assert!(rig.ft.sent() > 0);
}

#[test]
fn a_broken_hal_configuration_is_located_with_exit_code_2() {
    let _alone = crate::alone();
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("lab.ron");
    std::fs::write(
        &config,
        "HalConfig(\n  backend: Real,\n  hand: Some(Rh56Serial(port: \"/dev/ttyUSB0\", baud: 9600, id: 1)),\n)\n",
    )
    .unwrap();
    let o = redress(&["run", TREE, "--hal", config.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("lab.ron:3:") && err.contains("baud 9600"),
        "{err}"
    );
}

#[test]
fn a_device_that_does_not_answer_is_named_with_exit_code_2() {
    let _alone = crate::alone();
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("lab.ron");
    // Nothing listens on this port: the Modbus connection is refused.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap();
    std::fs::write(
        &config,
        format!("HalConfig(backend: Real, hand: Some(Rh56Modbus(address: \"{port}\", id: 1)))"),
    )
    .unwrap();
    let o = redress(&["run", TREE, "--hal", config.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("hand") && err.contains(&port.to_string()),
        "{err}"
    );
}

#[test]
fn a_franka_arm_needs_the_franka_feature() {
    let _alone = crate::alone();
    if cfg!(feature = "franka") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("lab.ron");
    std::fs::write(
        &config,
        "HalConfig(backend: Real, hand_arm: Some(Franka(address: \"172.16.0.2\")))",
    )
    .unwrap();
    let o = redress(&["run", TREE, "--hal", config.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", all(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--features franka"),
        "{}",
        all(&o)
    );
}
