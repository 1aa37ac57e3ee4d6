//! Injected faults (`Scenario::faults`, `crate::faults`) acting on the world: the window
//! faults on the devices every step, a slip of the n-th grasp when it is due, and each
//! fault's first effect logged.

use std::time::Duration;

use hal::{Clock, Vec3};

use super::world::Sim;
use crate::device::hand::Grip;
use crate::faults::{self, FaultEvent};
use crate::scenario::Fault;
use crate::tape::feed::HAND;

impl Sim {
    /// Set the window faults' effects on the devices at time `t`; returns the F/T
    /// sensor's (dropout, extra force along −z).
    pub(super) fn apply_faults(&mut self, t: f64) -> (bool, f64) {
        if self.scenario.faults.is_empty() {
            return (false, 0.0);
        }
        let (fx, acting) = faults::effects(&self.scenario.faults, t);
        for i in acting {
            self.log_fault(i, t);
        }
        for cam in [&mut self.wrist, &mut self.scene] {
            cam.blind = fx.no_tape;
            cam.shift = Vec3::x() * fx.mask_shift;
        }
        self.scanner.hole = fx.scan_hole.map(|r| (self.anatomy.wound, r));
        self.scanner.nan = fx.scan_nan;
        self.hand.overload = fx.pinch_extra;
        for (arm, (down, locked)) in [&mut self.hand_arm, &mut self.gripper_arm]
            .into_iter()
            .zip(fx.down.into_iter().zip(fx.ik_locked))
        {
            arm.ik_locked = locked;
            match down {
                Some(why) => arm.break_down(why.to_string()),
                // A fault for good never ends: only a link that came back gets here.
                None => arm.link_back(),
            }
        }
        (fx.dropout, fx.push)
    }

    /// The hand took hold of tape (a dressing's flap or the roll's): an injected slip of
    /// this grasp is set to come.
    pub(super) fn grasped(&mut self) {
        self.hand_grasps += 1;
        let now = self.clock.now();
        for (i, f) in self.scenario.faults.iter().enumerate() {
            if let Fault::GraspSlip { grasp, after_s } = *f
                && grasp == self.hand_grasps
            {
                self.slip_at = Some((now + Duration::from_secs_f64(after_s), i));
            }
        }
    }

    /// An injected slip whose time has come: the tape comes out of the pinch.
    pub(super) fn slip_if_due(&mut self) {
        let now = self.clock.now();
        let Some((at, fault)) = self.slip_at.filter(|(at, _)| now >= *at) else {
            return;
        };
        self.slip_at = None;
        if self.hand.holds_flap() {
            self.hand.grip = Grip::Empty;
            if let Some(c) = &mut self.cutter {
                c.feed.release(HAND);
            }
            self.log_fault(fault, at.as_secs_f64());
        }
    }

    /// The first effect of fault `fault`, at `time` s.
    pub(super) fn log_fault(&mut self, fault: usize, time: f64) {
        if self.fault_log.iter().any(|e| e.fault == fault) {
            return;
        }
        let name = self.scenario.faults.get(fault).map_or("?", |f| f.name());
        self.fault_log.push(FaultEvent { time, fault, name });
    }
}
