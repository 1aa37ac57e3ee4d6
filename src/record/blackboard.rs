//! The blackboard channel: after the first tick every slot that holds a value, then only
//! the slots each tick changed, keyed by scoped name. Values are compared exactly (floats
//! by their bits), so a seeded run writes the very same messages; and read back, for a
//! replay's blackboard at any time.

use std::time::Duration;

use bt_core::{Blackboard, Value};

use super::error::RecordError;
use super::json;
use super::read::Recording;
use super::schemas::Topic;
use super::shared::{Shared, nanos};

/// What the recording last wrote of each slot.
#[derive(Default)]
pub(crate) struct BoardLog {
    last: Vec<Option<Value>>,
    started: bool,
}

/// The same value, bit for bit (a NaN equals itself; custom values by identity).
pub(crate) fn same(a: &Option<Value>, b: &Option<Value>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(Value::Float(x)), Some(Value::Float(y))) => x.to_bits() == y.to_bits(),
        (Some(Value::FloatList(x)), Some(Value::FloatList(y))) => {
            x.len() == y.len()
                && x.iter()
                    .zip(y.iter())
                    .all(|(p, q)| p.to_bits() == q.to_bits())
        }
        (Some(x), Some(y)) => x.loosely_equals(y) && x.port_type() == y.port_type(),
        _ => false,
    }
}

impl BoardLog {
    /// Write the slots of `board` that changed since the last call (all of them the first
    /// time) as one message at `time`; nothing when none changed.
    pub(crate) fn write(&mut self, s: &mut Shared, time: Duration, board: &Blackboard) {
        let slots = board.slots().len();
        if self.last.len() != slots {
            self.last.resize(slots, None);
        }
        let buf = &mut s.buf;
        buf.clear();
        buf.push_str(r#"{"time":"#);
        json::num(buf, time.as_secs_f64(), 9);
        buf.push_str(r#","changes":{"#);
        let mut any = false;
        for (i, (info, now)) in board.entries().enumerate() {
            let now = now.cloned();
            if same(&now, &self.last[i]) && self.started {
                continue;
            }
            if !self.started && now.is_none() {
                continue;
            }
            if any {
                buf.push(',');
            }
            any = true;
            json::string(buf, &info.name);
            buf.push(':');
            match &now {
                Some(v) => {
                    buf.push_str(&serde_json::to_string(v).unwrap_or_else(|_| "null".into()))
                }
                None => buf.push_str("null"),
            }
            self.last[i] = now;
        }
        buf.push_str("}}");
        if any || !self.started {
            s.sink
                .write(Topic::Blackboard, nanos(time), s.buf.as_bytes());
        }
        self.started = true;
    }
}

/// One message of the blackboard channel: at robot time `time_ns`, these keys got these
/// values (`null`: emptied).
#[derive(Clone, Debug, PartialEq)]
pub struct BoardChange {
    /// Robot time, ns.
    pub time_ns: u64,
    /// Scoped key → its new value, in slot order.
    pub changes: Vec<(String, serde_json::Value)>,
}

/// Every message of `rec`'s blackboard channel, in order (none in a recording made
/// before the channel existed); a malformed one is an error naming it.
pub fn board_changes(path: &str, rec: &Recording) -> Result<Vec<BoardChange>, RecordError> {
    let topic = Topic::Blackboard.name();
    rec.on(topic)
        .enumerate()
        .map(|(n, m)| {
            let bad = |what: &str| RecordError::Malformed {
                path: path.to_string(),
                what: format!(
                    "message {} on {topic} (at {:.3} s): {what}",
                    n + 1,
                    m.log_time as f64 * 1e-9
                ),
            };
            let v: serde_json::Value =
                serde_json::from_slice(&m.data).map_err(|_| bad("not JSON"))?;
            let serde_json::Value::Object(changes) = &v["changes"] else {
                return Err(bad("no `changes` object"));
            };
            Ok(BoardChange {
                time_ns: m.log_time,
                changes: changes
                    .iter()
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
            })
        })
        .collect()
}
