//! What a recording says the tree did: its nodes (`redress.nodes`), every status
//! transition (`/bt/transitions`) and every failure with its code (`/bt/failures`), read
//! back and checked against each other.
//!
//! Recordings made before `/bt/failures` and the node table's `parent` and `children`
//! existed still read: a failure's code then comes from its error line on `/log`
//! (`failed: [code] …`, named by the node's path), and a node's parent from its path.

use std::collections::BTreeMap;

use bt_core::{NodeKind, NodeStatus};
use serde_json::Value;

use super::error::RecordError;
use super::meta::{FORMAT, META_FILES, META_HASHES, META_NODES, META_RUN};
use super::read::Recording;
use super::schemas::Topic;

/// One node of a recorded tree.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceNode {
    /// Its path from the root (`leg/Sequence/remove/grasp`).
    pub path: String,
    /// Its type (`Retry`, `GraspTape`).
    pub type_name: String,
    /// Its role.
    pub kind: NodeKind,
    /// Its `Named` label, if any.
    pub name: Option<String>,
    /// Where it is written: `file:line:column`.
    pub location: String,
    /// Its parent's id.
    pub parent: Option<usize>,
    /// Its children's ids, in order.
    pub children: Vec<usize>,
}

/// One node changing state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TraceTransition {
    /// The node's id.
    pub node: usize,
    /// State before.
    pub from: NodeStatus,
    /// State after.
    pub to: NodeStatus,
}

/// What a recording says its tree did.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// The tree's name (`redress.run`).
    pub tree: String,
    /// (path, recorded hash) of the tree file and each include, by path.
    pub files: Vec<(String, String)>,
    /// Every node, by id.
    pub nodes: Vec<TraceNode>,
    /// Every transition, in the order they happened.
    pub transitions: Vec<TraceTransition>,
    /// (node id, code) of every failure that started at a node, in order.
    pub failures: Vec<(usize, String)>,
}

/// The trace of `rec`, read from `path`: a malformed node table, transition or failure is
/// an error naming the record and what it lacks.
pub fn trace(path: &str, rec: &Recording) -> Result<Trace, RecordError> {
    let bad = |what: String| RecordError::Malformed {
        path: path.to_string(),
        what,
    };
    let run = rec
        .metadata
        .get(META_RUN)
        .ok_or_else(|| RecordError::NotRecording {
            path: path.into(),
            why: format!("it has no `{META_RUN}` metadata"),
        })?;
    match run.get("format").map(String::as_str) {
        Some(FORMAT) => {}
        found => {
            return Err(RecordError::Format {
                path: path.into(),
                found: found.unwrap_or("none").into(),
            });
        }
    }
    let hashes = rec.metadata.get(META_HASHES).cloned().unwrap_or_default();
    let texts = rec.metadata.get(META_FILES).cloned().unwrap_or_default();
    let files = texts
        .keys()
        .map(|p| (p.clone(), hashes.get(p).cloned().unwrap_or_default()))
        .collect();
    let nodes = nodes(rec).map_err(bad)?;
    let transitions = transitions(rec, nodes.len()).map_err(bad)?;
    let failures = failures(rec, &nodes).map_err(bad)?;
    Ok(Trace {
        tree: run.get("tree").cloned().unwrap_or_default(),
        files,
        nodes,
        transitions,
        failures,
    })
}

/// The node table, by id; parents and children from the paths where it has none.
fn nodes(rec: &Recording) -> Result<Vec<TraceNode>, String> {
    let table = rec
        .metadata
        .get(META_NODES)
        .filter(|t| !t.is_empty())
        .ok_or_else(|| format!("it has no `{META_NODES}` metadata (the node table)"))?;
    let mut nodes = Vec::with_capacity(table.len());
    for (i, (id, row)) in table.iter().enumerate() {
        let at = || format!("`{META_NODES}` entry {id:?}");
        if id.parse::<usize>().ok() != Some(i) {
            return Err(format!("{}: expected node id {i:06}", at()));
        }
        let v: Value =
            serde_json::from_str(row).map_err(|e| format!("{}: not JSON ({e})", at()))?;
        let text = |k: &str| {
            v[k].as_str()
                .map(str::to_string)
                .ok_or_else(|| format!("{}: no `{k}`", at()))
        };
        let kind = text("kind")?;
        let ids = |k: &str| -> Result<Option<Vec<usize>>, String> {
            match &v[k] {
                Value::Null => Ok(None),
                Value::Array(a) => a
                    .iter()
                    .map(|c| c.as_u64().map(|c| c as usize))
                    .collect::<Option<Vec<_>>>()
                    .map(Some)
                    .ok_or_else(|| format!("{}: `{k}` holds something other than node ids", at())),
                Value::Number(n) => n
                    .as_u64()
                    .map(|n| Some(vec![n as usize]))
                    .ok_or_else(|| format!("{}: `{k}` is not a node id", at())),
                _ => Err(format!("{}: `{k}` is not a node id", at())),
            }
        };
        nodes.push(TraceNode {
            path: text("path")?,
            type_name: text("type")?,
            kind: kind_of(&kind).ok_or_else(|| format!("{}: unknown kind {kind:?}", at()))?,
            name: v["name"].as_str().map(str::to_string),
            location: text("location")?,
            parent: ids("parent")?.and_then(|p| p.first().copied()),
            children: ids("children")?.unwrap_or_default(),
        });
    }
    let recorded = table
        .values()
        .next()
        .is_some_and(|row| row.contains("\"children\""));
    if !recorded {
        link_by_path(&mut nodes);
    }
    let n = nodes.len();
    for (i, node) in nodes.iter().enumerate() {
        if node.parent.is_some_and(|p| p >= n) || node.children.iter().any(|&c| c >= n) {
            return Err(format!(
                "`{META_NODES}` entry {i:06} names a node the table does not hold"
            ));
        }
    }
    Ok(nodes)
}

/// Parents and children of a table recorded without them: a node's parent is the node
/// whose path is its own without the last part; ids are in child order.
fn link_by_path(nodes: &mut [TraceNode]) {
    let ids: BTreeMap<String, usize> = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.path.clone(), i))
        .collect();
    for i in 0..nodes.len() {
        let parent = nodes[i]
            .path
            .rsplit_once('/')
            .and_then(|(up, _)| ids.get(up).copied());
        nodes[i].parent = parent;
        if let Some(p) = parent {
            nodes[p].children.push(i);
        }
    }
}

fn kind_of(s: &str) -> Option<NodeKind> {
    Some(match s {
        "action" => NodeKind::Action,
        "condition" => NodeKind::Condition,
        "control" => NodeKind::Control,
        "decorator" => NodeKind::Decorator,
        "subtree" => NodeKind::SubTree,
        _ => return None,
    })
}

fn status_of(s: &str) -> Option<NodeStatus> {
    Some(match s {
        "Idle" => NodeStatus::Idle,
        "Running" => NodeStatus::Running,
        "Success" => NodeStatus::Success,
        "Failure" => NodeStatus::Failure,
        _ => return None,
    })
}

/// Where a message is, for errors: its topic, its number there and its robot time.
fn place(topic: &str, n: usize, log_time: u64) -> String {
    format!(
        "message {} on {topic} (at {:.3} s)",
        n + 1,
        log_time as f64 * 1e-9
    )
}

fn transitions(rec: &Recording, nodes: usize) -> Result<Vec<TraceTransition>, String> {
    let topic = Topic::Transitions.name();
    rec.on(topic)
        .enumerate()
        .map(|(n, m)| {
            let v = m.json();
            let at = || place(topic, n, m.log_time);
            let state = |k: &str| {
                v[k].as_str()
                    .and_then(status_of)
                    .ok_or_else(|| format!("{}: no `{k}` state", at()))
            };
            let node = v["node"]
                .as_u64()
                .map(|i| i as usize)
                .filter(|&i| i < nodes)
                .ok_or_else(|| format!("{}: no node of the tree's {nodes}", at()))?;
            Ok(TraceTransition {
                node,
                from: state("from")?,
                to: state("to")?,
            })
        })
        .collect()
}

/// Failures from `/bt/failures`, or from `/log`'s error lines in a recording without it.
fn failures(rec: &Recording, nodes: &[TraceNode]) -> Result<Vec<(usize, String)>, String> {
    let topic = Topic::Failures.name();
    if rec.channels.values().any(|t| t == topic) {
        return rec
            .on(topic)
            .enumerate()
            .map(|(n, m)| {
                let v = m.json();
                let at = || place(topic, n, m.log_time);
                let node = v["node"]
                    .as_u64()
                    .map(|i| i as usize)
                    .filter(|&i| i < nodes.len())
                    .ok_or_else(|| format!("{}: no node of the tree's {}", at(), nodes.len()))?;
                let code = v["code"]
                    .as_str()
                    .ok_or_else(|| format!("{}: no `code`", at()))?;
                Ok((node, code.to_string()))
            })
            .collect();
    }
    let ids: BTreeMap<&str, usize> = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.path.as_str(), i))
        .collect();
    Ok(rec
        .on(Topic::Log.name())
        .filter_map(|m| {
            let v = m.json();
            let code = v["message"]
                .as_str()?
                .strip_prefix("failed: [")?
                .split(']')
                .next()?
                .to_string();
            let node = *ids.get(v["name"].as_str()?)?;
            (v["level"] == 4).then_some((node, code))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recording(nodes: &[&str], transitions: &[&str], logs: &[&str]) -> Recording {
        let mut rec = Recording::default();
        rec.metadata.insert(
            META_RUN.into(),
            BTreeMap::from([
                ("format".into(), FORMAT.into()),
                ("tree".into(), "t".into()),
            ]),
        );
        rec.metadata.insert(
            META_NODES.into(),
            nodes
                .iter()
                .enumerate()
                .map(|(i, row)| (format!("{i:06}"), row.to_string()))
                .collect(),
        );
        let message = |topic: Topic, data: &str| super::super::read::Message {
            topic: topic.name().into(),
            schema: topic.schema_name().into(),
            log_time: 0,
            publish_time: 0,
            sequence: 0,
            data: data.as_bytes().to_vec(),
        };
        rec.channels.insert(0, Topic::Transitions.name().into());
        rec.channels.insert(1, Topic::Log.name().into());
        rec.messages
            .extend(transitions.iter().map(|t| message(Topic::Transitions, t)));
        rec.messages
            .extend(logs.iter().map(|l| message(Topic::Log, l)));
        rec
    }

    const OLD_NODES: [&str; 3] = [
        r#"{"path":"t/Fallback","type":"Fallback","kind":"control","name":null,"location":"t.ron:3:19"}"#,
        r#"{"path":"t/Fallback/AlwaysFailure[0]","type":"AlwaysFailure","kind":"action","name":null,"location":"t.ron:3:29"}"#,
        r#"{"path":"t/Fallback/AlwaysSuccess[1]","type":"AlwaysSuccess","kind":"action","name":null,"location":"t.ron:3:60"}"#,
    ];

    #[test]
    fn a_recording_without_parents_or_failures_links_nodes_by_path_and_codes_by_log_line() {
        let rec = recording(
            &OLD_NODES,
            &[r#"{"node":1,"from":"Idle","to":"Failure"}"#],
            &[
                r#"{"level":4,"message":"failed: [failure] returned Failure","name":"t/Fallback/AlwaysFailure[0]"}"#,
                r#"{"level":2,"message":"failed: [not] a failure","name":"t/Fallback/AlwaysFailure[0]"}"#,
            ],
        );
        let t = trace("old.mcap", &rec).expect("reads");
        assert_eq!(t.nodes[0].children, [1, 2]);
        assert_eq!(t.nodes[2].parent, Some(0));
        assert_eq!(t.nodes[0].parent, None);
        assert_eq!(t.failures, [(1, "failure".to_string())]);
        assert_eq!(
            t.transitions,
            [TraceTransition {
                node: 1,
                from: NodeStatus::Idle,
                to: NodeStatus::Failure
            }]
        );
    }

    #[test]
    fn another_format_and_bad_rows_are_refused_with_where() {
        let mut rec = recording(&OLD_NODES, &[], &[]);
        if let Some(run) = rec.metadata.get_mut(META_RUN) {
            run.insert("format".into(), "0".into());
        }
        let e = trace("f.mcap", &rec).unwrap_err().to_string();
        assert!(e.contains("f.mcap") && e.contains("format 0"), "{e}");

        let rec = recording(
            &OLD_NODES,
            &[r#"{"node":7,"from":"Idle","to":"Running"}"#],
            &[],
        );
        let e = trace("n.mcap", &rec).unwrap_err().to_string();
        assert!(
            e.contains("n.mcap") && e.contains("message 1 on /bt/transitions"),
            "{e}"
        );
        let rec = recording(&[r#"{"path":"t"}"#], &[], &[]);
        let e = trace("r.mcap", &rec).unwrap_err().to_string();
        assert!(
            e.contains("`redress.nodes` entry \"000000\": no `kind`"),
            "{e}"
        );
    }
}
