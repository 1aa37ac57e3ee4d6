//! The tree observer of a recording: transitions on `/bt/transitions`, log lines on `/log`,
//! the blackboard's changes on `/bt/blackboard`.

use std::time::{Duration, Instant};

use bt_core::{Blackboard, Failure, NodeId, NodeInfo, NodeKind, NodeStatus, Observer, Transition};

use super::blackboard::BoardLog;
use super::json;
use super::meta::kind_name;
use super::schemas::Topic;
use super::shared::{SharedRef, lock, nanos};

/// What a transition or log message says about its node, escaped once at the start.
pub(crate) struct NodeRow {
    /// `"node":N,"path":..,"name":..,"type":..,"kind":..`
    pub(crate) fields: String,
    /// The path as a JSON string.
    pub(crate) path: String,
    /// The tree file the node is written in, as a JSON string.
    pub(crate) file: String,
    /// Its line there.
    pub(crate) line: u32,
    /// An action or a condition.
    pub(crate) leaf: bool,
}

/// A [`NodeRow`] per node id.
pub(crate) struct NodeTable {
    pub(crate) rows: Vec<NodeRow>,
}

impl NodeTable {
    /// The rows of a tree's nodes.
    pub(crate) fn new(nodes: &[NodeInfo]) -> Self {
        let rows = nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let mut path = String::new();
                json::string(&mut path, &n.path);
                let mut fields = format!(r#""node":{i},"path":{path},"name":"#);
                json::string(&mut fields, n.name.as_deref().unwrap_or(&n.type_name));
                fields.push_str(r#","type":"#);
                json::string(&mut fields, &n.type_name);
                fields.push_str(r#","kind":"#);
                json::string(&mut fields, kind_name(n.kind));
                // `file:line:column`; a file name may itself hold colons.
                let mut parts = n.location.rsplitn(3, ':');
                let _column = parts.next();
                let line = parts.next().and_then(|l| l.parse().ok()).unwrap_or(0);
                let mut file = String::new();
                json::string(&mut file, parts.next().unwrap_or(&n.location));
                NodeRow {
                    fields,
                    path,
                    file,
                    line,
                    leaf: matches!(n.kind, NodeKind::Action | NodeKind::Condition),
                }
            })
            .collect();
        NodeTable { rows }
    }
}

/// Writes a tree's transitions and log lines to its recording.
pub(crate) struct RecordObserver {
    shared: SharedRef,
    nodes: std::sync::Arc<NodeTable>,
    board: BoardLog,
}

impl RecordObserver {
    pub(crate) fn new(shared: SharedRef, nodes: std::sync::Arc<NodeTable>) -> Self {
        RecordObserver {
            shared,
            nodes,
            board: BoardLog::default(),
        }
    }
}

fn status(s: NodeStatus) -> &'static str {
    match s {
        NodeStatus::Idle => "Idle",
        NodeStatus::Running => "Running",
        NodeStatus::Success => "Success",
        NodeStatus::Failure => "Failure",
    }
}

/// Robot time in seconds, to the nanosecond.
fn seconds(out: &mut String, t: Duration) {
    json::num(out, t.as_secs_f64(), 9);
}

impl Observer for RecordObserver {
    fn on_transition(&mut self, t: &Transition<'_>) {
        let started = Instant::now();
        let mut guard = lock(&self.shared);
        let s = &mut *guard;
        if !s.sink.is_open() {
            return;
        }
        let row = self.nodes.rows.get(t.node.index());
        let buf = &mut s.buf;
        buf.clear();
        buf.push_str(r#"{"time":"#);
        seconds(buf, t.time);
        buf.push(',');
        node_fields(buf, row, t.node, t.path, t.node_type);
        buf.push_str(r#","from":""#);
        buf.push_str(status(t.from));
        buf.push_str(r#"","to":""#);
        buf.push_str(status(t.to));
        buf.push_str(r#""}"#);
        s.sink
            .write(Topic::Transitions, nanos(t.time), s.buf.as_bytes());
        if row.is_some_and(|r| r.leaf)
            && let Some(running) = s.running.get_mut(t.node.index())
        {
            let now = t.to == NodeStatus::Running;
            if *running != now {
                *running = now;
                s.active_dirty = true;
            }
        }
        s.cost += started.elapsed();
    }

    fn on_log(&mut self, time: Duration, node: NodeId, path: &str, message: &str) {
        self.log(time, node, path, 2, message);
    }

    // A failure's reason is kept by the tree only for the last one: the recording keeps
    // every one (retried steps, the cause of an abort), with its code on `/bt/failures`
    // and as an error line.
    fn on_failure(&mut self, time: Duration, node: NodeId, path: &str, reason: &Failure) {
        self.failure(time, node, path, reason);
        let message = format!("failed: [{}] {}", reason.code, reason.message);
        self.log(time, node, path, 4, &message);
    }

    fn on_tick_end(&mut self, time: Duration, board: &Blackboard) {
        let started = Instant::now();
        let mut guard = lock(&self.shared);
        let s = &mut *guard;
        if !s.sink.is_open() {
            return;
        }
        self.board.write(s, time, board);
        s.cost += started.elapsed();
    }
}

impl RecordObserver {
    /// A `redress.bt.Failure` message of `node`.
    fn failure(&mut self, time: Duration, node: NodeId, path: &str, reason: &Failure) {
        let started = Instant::now();
        let mut guard = lock(&self.shared);
        let s = &mut *guard;
        if !s.sink.is_open() {
            return;
        }
        let buf = &mut s.buf;
        buf.clear();
        buf.push_str(r#"{"time":"#);
        seconds(buf, time);
        buf.push(',');
        node_fields(buf, self.nodes.rows.get(node.index()), node, path, "");
        buf.push_str(r#","code":"#);
        json::string(buf, &reason.code);
        buf.push_str(r#","message":"#);
        json::string(buf, &reason.message);
        buf.push('}');
        s.sink.write(Topic::Failures, nanos(time), s.buf.as_bytes());
        s.cost += started.elapsed();
    }

    /// A `foxglove.Log` line of `node` at `level` (2 info, 4 error).
    fn log(&mut self, time: Duration, node: NodeId, path: &str, level: u8, message: &str) {
        let started = Instant::now();
        let mut guard = lock(&self.shared);
        let s = &mut *guard;
        if !s.sink.is_open() {
            return;
        }
        let row = self.nodes.rows.get(node.index());
        let buf = &mut s.buf;
        buf.clear();
        log_line(buf, nanos(time), level, message, row, path);
        s.sink.write(Topic::Log, nanos(time), s.buf.as_bytes());
        s.cost += started.elapsed();
    }
}

/// `"node":N,"path":..,"name":..,"type":..,"kind":..` of a node, from its row; a node the
/// table does not know (cannot happen with the tree's own nodes) by its id, path and type.
fn node_fields(buf: &mut String, row: Option<&NodeRow>, node: NodeId, path: &str, ty: &str) {
    match row {
        Some(r) => buf.push_str(&r.fields),
        None => {
            buf.push_str(&format!(r#""node":{},"path":"#, node.index()));
            json::string(buf, path);
            buf.push_str(r#","name":"","type":"#);
            json::string(buf, ty);
            buf.push_str(r#","kind":"""#);
        }
    }
}

/// A `foxglove.Log` message; `row` names the node, else `name` does.
pub(crate) fn log_line(
    buf: &mut String,
    ns: u64,
    level: u8,
    message: &str,
    row: Option<&NodeRow>,
    name: &str,
) {
    buf.push_str(r#"{"timestamp":"#);
    json::time(buf, ns);
    buf.push_str(&format!(r#","level":{level},"message":"#));
    json::string(buf, message);
    buf.push_str(r#","name":"#);
    match row {
        Some(r) => {
            buf.push_str(&r.path);
            buf.push_str(r#","file":"#);
            buf.push_str(&r.file);
            buf.push_str(&format!(r#","line":{}}}"#, r.line));
        }
        None => {
            json::string(buf, name);
            buf.push_str(r#","file":"","line":0}"#);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_locations_split_into_file_and_line() {
        let node = NodeInfo {
            path: "t/Sequence/Wait[0]".into(),
            type_name: "Wait".into(),
            kind: NodeKind::Action,
            name: None,
            parent: None,
            children: Vec::new(),
            tree: "t".into(),
            location: "C:/trees/t.ron:12:9".into(),
            params: Vec::new(),
        };
        let table = NodeTable::new(std::slice::from_ref(&node));
        let r = &table.rows[0];
        assert_eq!(r.file, "\"C:/trees/t.ron\"");
        assert_eq!(r.line, 12);
        assert!(r.leaf);
        let mut buf = String::new();
        log_line(&mut buf, 1_000_000, 2, "hello", Some(r), "");
        let v: serde_json::Value = serde_json::from_str(&buf).expect("valid JSON");
        assert_eq!(v["name"], "t/Sequence/Wait[0]");
        assert_eq!(v["line"], 12);
        assert_eq!(v["timestamp"]["nsec"], 1_000_000);
    }
}
