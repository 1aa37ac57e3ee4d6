//! The channels of a run recording and the JSON Schemas that describe them.
//!
//! Foxglove recognises its own types by schema name (`foxglove.Log`, `foxglove.SceneUpdate`,
//! `foxglove.FrameTransforms`) and uses a schema's properties to offer message paths in
//! plots; the schemas here follow the field names of Foxglove's published JSON Schemas,
//! without their optional extras (message ids, lineage).

use serde_json::{Value, json};

/// One channel of a recording.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Topic {
    /// Every node status transition (`redress.bt.Transition`).
    Transitions,
    /// The leaves running after each tick that changed them (`redress.bt.Active`).
    Active,
    /// Every failure that started at a node, with its code (`redress.bt.Failure`).
    Failures,
    /// The blackboard's values that a tick changed, by key (`redress.bt.Blackboard`).
    Blackboard,
    /// Log lines of the tree and the safety envelope (`foxglove.Log`).
    Log,
    /// Safety envelope events (`redress.SafetyEvent`).
    Safety,
    /// The F/T sensor's wrench, sensor frame (`redress.Wrench`).
    Wrench,
    /// Force magnitudes and tape tensions, true and measured (`redress.Forces`).
    Forces,
    /// Joint positions, hand and gripper (`redress.Arms`).
    Arms,
    /// Tool poses (`foxglove.FrameTransforms`).
    Tf,
    /// Arm bases and the F/T sensor mount, once (`foxglove.FrameTransforms`).
    TfStatic,
    /// The skin and the wound, once (`foxglove.SceneUpdate`).
    SceneSkin,
    /// Markers locked to the tools, once (`foxglove.SceneUpdate`).
    SceneTools,
    /// Fresh tape strips coloured by adhesion state (`foxglove.SceneUpdate`).
    SceneTapes,
    /// The gauze pad (`foxglove.SceneUpdate`).
    SceneGauze,
    /// The tape end being lifted, lifted and stuck parts (`foxglove.SceneUpdate`).
    SceneEdge,
    /// The run's report, at its end (`redress.RunSummary`).
    Summary,
}

impl Topic {
    /// Every channel, in the order they are added to a file.
    pub const ALL: [Topic; 17] = [
        Topic::Transitions,
        Topic::Active,
        Topic::Failures,
        Topic::Blackboard,
        Topic::Log,
        Topic::Safety,
        Topic::Wrench,
        Topic::Forces,
        Topic::Arms,
        Topic::Tf,
        Topic::TfStatic,
        Topic::SceneSkin,
        Topic::SceneTools,
        Topic::SceneTapes,
        Topic::SceneGauze,
        Topic::SceneEdge,
        Topic::Summary,
    ];

    /// The channel's topic.
    pub fn name(self) -> &'static str {
        match self {
            Topic::Transitions => "/bt/transitions",
            Topic::Active => "/bt/active",
            Topic::Failures => "/bt/failures",
            Topic::Blackboard => "/bt/blackboard",
            Topic::Log => "/log",
            Topic::Safety => "/safety",
            Topic::Wrench => "/ft/wrench",
            Topic::Forces => "/forces",
            Topic::Arms => "/arms",
            Topic::Tf => "/tf",
            Topic::TfStatic => "/tf_static",
            Topic::SceneSkin => "/scene/skin",
            Topic::SceneTools => "/scene/tools",
            Topic::SceneTapes => "/scene/tapes",
            Topic::SceneGauze => "/scene/gauze",
            Topic::SceneEdge => "/scene/edge",
            Topic::Summary => "/run/summary",
        }
    }

    /// The name of its schema.
    pub fn schema_name(self) -> &'static str {
        match self {
            Topic::Transitions => "redress.bt.Transition",
            Topic::Active => "redress.bt.Active",
            Topic::Failures => "redress.bt.Failure",
            Topic::Blackboard => "redress.bt.Blackboard",
            Topic::Log => "foxglove.Log",
            Topic::Safety => "redress.SafetyEvent",
            Topic::Wrench => "redress.Wrench",
            Topic::Forces => "redress.Forces",
            Topic::Arms => "redress.Arms",
            Topic::Tf | Topic::TfStatic => "foxglove.FrameTransforms",
            Topic::SceneSkin
            | Topic::SceneTools
            | Topic::SceneTapes
            | Topic::SceneGauze
            | Topic::SceneEdge => "foxglove.SceneUpdate",
            Topic::Summary => "redress.RunSummary",
        }
    }

    /// Its JSON Schema.
    pub fn schema(self) -> Value {
        match self {
            Topic::Transitions => transition(),
            Topic::Active => object(
                "redress.bt.Active",
                "The leaves running after a tick that changed them",
                json!({
                    "time": num("Robot time, s"),
                    "leaf": text("The first running leaf's path (empty when none runs)"),
                    "leaves": {"type": "array", "items": {"type": "string"}, "description": "Every running leaf's path"},
                }),
            ),
            Topic::Failures => object(
                "redress.bt.Failure",
                "A failure that started at a node (a leaf that failed, a decorator that gave up), retried or not",
                json!({
                    "time": num("Robot time of the tick, s"),
                    "node": {"type": "integer", "description": "Node id"},
                    "path": text("Full path of the node"),
                    "name": text("The node's `Named` label, or its type"),
                    "type": text("Node type"),
                    "kind": text("action, condition, control, decorator or subtree"),
                    "code": text("The failure's code, one its node type declares (`redress nodes TYPE`)"),
                    "message": text("The failure's reason in words"),
                }),
            ),
            Topic::Log => object(
                "foxglove.Log",
                "A log message",
                json!({
                    "timestamp": time("Timestamp of log message"),
                    "level": {"type": "integer", "description": "Log level: 1 debug, 2 info, 3 warning, 4 error, 5 fatal"},
                    "message": text("Log message"),
                    "name": text("The node's path, or `safety`"),
                    "file": text("The tree file the node is written in"),
                    "line": {"type": "integer", "minimum": 0, "description": "Line of the node in that file"},
                }),
            ),
            Topic::Safety => object(
                "redress.SafetyEvent",
                "Something the safety envelope did",
                json!({
                    "time": num("Robot time, s"),
                    "kind": text("force_limit, stale_force_data, sensor_fault, limit_set, limit_restored, pinch_limit, pinch_clamped or cleared"),
                    "text": text("The event in words"),
                    "force": num("Measured or asked force, N (force_limit, pinch_limit, pinch_clamped)"),
                    "limit": num("Force limit, N (force_limit, limit_set, limit_restored, pinch_limit, pinch_clamped)"),
                }),
            ),
            Topic::Wrench => object(
                "redress.Wrench",
                "The F/T sensor's wrench, with its noise, in the sensor frame",
                json!({
                    "timestamp": time("When the sensor measured it"),
                    "frame_id": text("ft_sensor"),
                    "force": vector("Force, N"),
                    "torque": vector("Torque, N·m"),
                }),
            ),
            Topic::Forces => object(
                "redress.Forces",
                "Force magnitudes and tensions; true values are null on a real robot",
                json!({
                    "ft": num("F/T force magnitude, N (measured)"),
                    "hand_ext": num("The hand arm's external force estimate, N"),
                    "gripper_ext": num("The gripper arm's external force estimate, N"),
                    "skin_true": num("True force of the skin on the fingertip, N"),
                    "skin_peak_true": num("Largest true force on the skin now (tools, tape, peel front), N"),
                    "peel_tension": num("Tension of the dressing's held flap, N"),
                    "peel_skin_load": num("The peel front's pull on the skin, N"),
                    "peel_angle_deg": num("Peel angle, degrees"),
                    "lifted_mm": num("Lifted length of the tape end, mm"),
                    "unwound_mm": num("Tape off the roll, mm"),
                    "unwind_tension": num("Tension of the tape coming off the roll, N"),
                }),
            ),
            Topic::Arms => object(
                "redress.Arms",
                "Joint positions of both arms, the gripper and the hand",
                json!({
                    "hand_joints": {"type": "array", "items": {"type": "number"}, "description": "Hand arm joint positions, rad"},
                    "gripper_joints": {"type": "array", "items": {"type": "number"}, "description": "Gripper arm joint positions, rad"},
                    "hand_speed": num("Fingertip speed, m/s"),
                    "gripper_speed": num("Gripper tool speed, m/s"),
                    "gripper_closed": {"type": "boolean"},
                    "flap_held": {"type": "boolean", "description": "The pinch holds the dressing's flap (simulator)"},
                    "gripper_holds_tape": {"type": "boolean", "description": "The gripper holds tape (simulator)"},
                }),
            ),
            Topic::Tf | Topic::TfStatic => frame_transforms(),
            Topic::SceneSkin
            | Topic::SceneTools
            | Topic::SceneTapes
            | Topic::SceneGauze
            | Topic::SceneEdge => scene_update(),
            Topic::Blackboard => object(
                "redress.bt.Blackboard",
                "The blackboard slots a tick changed (the first message: every slot that holds a value)",
                json!({
                    "time": num("Robot time, s"),
                    "changes": {
                        "type": "object",
                        "description": "Scoped key (`strips`, `apply_strip#2/pattern`) → its new value (null: emptied)",
                    },
                }),
            ),
            Topic::Summary => object(
                "redress.RunSummary",
                "How the run ended: the report `redress run` prints",
                json!({}),
            ),
        }
    }
}

fn object(title: &str, description: &str, properties: Value) -> Value {
    json!({"title": title, "description": description, "type": "object", "properties": properties})
}

fn num(description: &str) -> Value {
    json!({"type": "number", "description": description})
}

fn text(description: &str) -> Value {
    json!({"type": "string", "description": description})
}

fn time(description: &str) -> Value {
    json!({
        "type": "object", "title": "time", "description": description,
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999},
        },
    })
}

fn xyz(title: &str, description: &str) -> Value {
    json!({
        "title": title, "type": "object", "description": description,
        "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}},
        "required": ["x", "y", "z"],
    })
}

fn vector(description: &str) -> Value {
    xyz("foxglove.Vector3", description)
}

fn quaternion() -> Value {
    json!({
        "title": "foxglove.Quaternion", "type": "object",
        "properties": {
            "x": {"type": "number"}, "y": {"type": "number"},
            "z": {"type": "number"}, "w": {"type": "number"},
        },
        "required": ["x", "y", "z", "w"],
    })
}

fn pose() -> Value {
    json!({
        "title": "foxglove.Pose", "type": "object",
        "properties": {"position": vector("Position"), "orientation": quaternion()},
        "required": ["position", "orientation"],
    })
}

fn color() -> Value {
    json!({
        "title": "foxglove.Color", "type": "object",
        "properties": {
            "r": {"type": "number"}, "g": {"type": "number"},
            "b": {"type": "number"}, "a": {"type": "number"},
        },
        "required": ["r", "g", "b", "a"],
    })
}

fn array(items: Value) -> Value {
    json!({"type": "array", "items": items})
}

fn transition() -> Value {
    object(
        "redress.bt.Transition",
        "A node changing state; plot `/bt/transitions{path==\"…\"}.to` in a State Transitions panel",
        json!({
            "time": num("Robot time of the tick, s"),
            "node": {"type": "integer", "description": "Node id"},
            "path": text("Full path of the node"),
            "name": text("The node's `Named` label, or its type"),
            "type": text("Node type"),
            "kind": text("action, condition, control, decorator or subtree"),
            "from": text("State before: Idle, Running, Success or Failure"),
            "to": text("State after"),
        }),
    )
}

fn frame_transforms() -> Value {
    let transform = json!({
        "title": "foxglove.FrameTransform", "type": "object",
        "properties": {
            "timestamp": time("Timestamp of transform"),
            "parent_frame_id": text("Name of the parent frame"),
            "child_frame_id": text("Name of the child frame"),
            "translation": vector("Position of the child frame's origin in the parent frame"),
            "rotation": quaternion(),
        },
        "required": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"],
    });
    let mut v = object(
        "foxglove.FrameTransforms",
        "An array of FrameTransform messages",
        json!({"transforms": array(transform)}),
    );
    v["required"] = json!(["transforms"]);
    v
}

fn scene_update() -> Value {
    let lines = json!({
        "title": "foxglove.LinePrimitive", "type": "object",
        "properties": {
            "type": {"type": "integer", "description": "0 line strip, 1 line loop, 2 line list"},
            "pose": pose(),
            "thickness": {"type": "number"},
            "scale_invariant": {"type": "boolean"},
            "points": array(xyz("foxglove.Point3", "A point")),
            "color": color(),
            "colors": array(color()),
            "indices": array(json!({"type": "integer", "minimum": 0})),
        },
        "required": ["type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"],
    });
    let triangles = json!({
        "title": "foxglove.TriangleListPrimitive", "type": "object",
        "properties": {
            "pose": pose(),
            "points": array(xyz("foxglove.Point3", "A vertex")),
            "color": color(),
            "colors": array(color()),
            "indices": array(json!({"type": "integer", "minimum": 0})),
        },
        "required": ["pose", "points", "color", "colors", "indices"],
    });
    let spheres = json!({
        "title": "foxglove.SpherePrimitive", "type": "object",
        "properties": {"pose": pose(), "size": vector("Diameter along each axis"), "color": color()},
        "required": ["pose", "size", "color"],
    });
    let any = json!({"type": "object"});
    let entity = json!({
        "title": "foxglove.SceneEntity", "type": "object",
        "properties": {
            "timestamp": time("Timestamp of the entity"),
            "frame_id": text("Frame of reference"),
            "id": text("Identifier: an entity replaces any prior one with its id on its topic"),
            "lifetime": {
                "type": "object", "title": "duration",
                "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}},
            },
            "frame_locked": {"type": "boolean"},
            "metadata": array(json!({
                "title": "foxglove.KeyValuePair", "type": "object",
                "properties": {"key": {"type": "string"}, "value": {"type": "string"}},
                "required": ["key", "value"],
            })),
            "arrows": array(any.clone()),
            "cubes": array(any.clone()),
            "spheres": array(spheres),
            "cylinders": array(any.clone()),
            "lines": array(lines),
            "triangles": array(triangles),
            "texts": array(any.clone()),
            "models": array(any),
        },
        "required": ["timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata",
            "arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"],
    });
    let deletion = json!({
        "title": "foxglove.SceneEntityDeletion", "type": "object",
        "properties": {
            "timestamp": time("Only matching entities earlier than this are deleted"),
            "type": {"type": "integer", "description": "0 matching id, 1 all"},
            "id": {"type": "string"},
        },
        "required": ["timestamp", "type", "id"],
    });
    object(
        "foxglove.SceneUpdate",
        "An update to the entities displayed in a 3D scene",
        json!({"deletions": array(deletion), "entities": array(entity)}),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_channel_has_a_distinct_topic_and_a_titled_schema() {
        let mut topics: Vec<_> = Topic::ALL.iter().map(|t| t.name()).collect();
        topics.sort_unstable();
        topics.dedup();
        assert_eq!(topics.len(), Topic::ALL.len());
        for t in Topic::ALL {
            let s = t.schema();
            assert_eq!(s["title"], t.schema_name(), "{t:?}");
            assert_eq!(s["type"], "object", "{t:?}");
        }
    }
}
