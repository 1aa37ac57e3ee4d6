//! `meta/info.json`: the dataset's schema (its features, with dtype, shape and names),
//! frame rate, totals and path templates, as `lerobot.datasets.utils.DatasetInfo` has them;
//! and the features a demonstration dataset has.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::LerobotError;

/// The LeRobot dataset format this build writes and reads (`meta/info.json`'s
/// `codebase_version`), as defined by `lerobot/datasets/dataset_metadata.py`.
pub const CODEBASE_VERSION: &str = "v3.0";

/// Where the info file is, from the dataset's folder.
pub const INFO_PATH: &str = "meta/info.json";
/// LeRobot's path template of the frame files (`DEFAULT_DATA_PATH`).
pub const DATA_PATH: &str = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet";
/// LeRobot's path template of the episode metadata files (`DEFAULT_EPISODES_PATH`).
pub const EPISODES_PATH: &str =
    "meta/episodes/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet";
/// LeRobot's default number of files per chunk folder (`DEFAULT_CHUNK_SIZE`).
pub const CHUNKS_SIZE: u64 = 1000;
/// LeRobot's default size at which a data file is closed and the next begun, MB.
pub const DATA_FILES_SIZE_MB: u64 = 100;
/// LeRobot's default size of a video file, MB (no videos here; the field is required).
pub const VIDEO_FILES_SIZE_MB: u64 = 200;

/// The mask image: tape in the red channel, fingertip in the green.
pub const IMAGE: &str = "observation.images.segmentation";
/// Force (N) and tip displacement (m) in the tip frame, float32.
pub const STATE: &str = "observation.state";
/// The commanded displacement (m) in the tip frame, float32.
pub const ACTION: &str = "action";
/// The step's time since the attempt began, s, exactly (float64).
pub const EXACT_T: &str = "redress.t";
/// `observation.state` exactly (float64).
pub const EXACT_STATE: &str = "redress.state";
/// `action` exactly (float64).
pub const EXACT_ACTION: &str = "redress.action";
/// LeRobot's per-frame index columns (`DEFAULT_FEATURES`), each shape (1,).
pub const INDEX_FEATURES: [(&str, &str); 5] = [
    ("timestamp", "float32"),
    ("frame_index", "int64"),
    ("episode_index", "int64"),
    ("index", "int64"),
    ("task_index", "int64"),
];

/// The names of `observation.state`'s six values.
pub const STATE_NAMES: [&str; 6] = ["force_x", "force_y", "force_z", "tip_x", "tip_y", "tip_z"];
/// The names of `action`'s three values.
pub const ACTION_NAMES: [&str; 3] = ["dx", "dy", "dz"];

/// One feature of `meta/info.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Feature {
    /// `float32`, `float64`, `int64`, `image`, `video`, `string`, …
    pub dtype: String,
    /// The shape of one frame's value: `[1]` for a scalar, `[H, W, C]` for an image.
    pub shape: Vec<u64>,
    /// Names of the values (a list, or for images the axes), or null.
    #[serde(default)]
    pub names: Value,
    /// Extra information (images: `is_depth_map`); absent for plain values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub info: Option<Value>,
}

/// `meta/info.json`, in the order of LeRobot's `DatasetInfo`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Info {
    /// The format version: [`CODEBASE_VERSION`].
    pub codebase_version: String,
    /// The robot, free text.
    #[serde(default)]
    pub robot_type: Option<String>,
    /// Number of episodes.
    pub total_episodes: u64,
    /// Number of frames, all episodes together.
    pub total_frames: u64,
    /// Number of distinct tasks.
    pub total_tasks: u64,
    /// Files per chunk folder.
    pub chunks_size: u64,
    /// Size at which a data file is closed, MB.
    pub data_files_size_in_mb: u64,
    /// Size at which a video file is closed, MB.
    pub video_files_size_in_mb: u64,
    /// Frames per second (LeRobot requires an integer).
    pub fps: u32,
    /// Named episode ranges, `"train": "0:N"`.
    #[serde(default)]
    pub splits: BTreeMap<String, String>,
    /// Template of the frame files' paths.
    pub data_path: String,
    /// Template of the video files' paths; null without videos.
    #[serde(default)]
    pub video_path: Option<String>,
    /// The features, by key.
    pub features: BTreeMap<String, Feature>,
}

fn plain(dtype: &str, shape: &[u64], names: Value) -> Feature {
    Feature {
        dtype: dtype.into(),
        shape: shape.to_vec(),
        names,
        info: None,
    }
}

/// The features of a demonstration dataset whose masks are `width`×`height`.
pub fn demo_features(width: u32, height: u32) -> BTreeMap<String, Feature> {
    let mut f = BTreeMap::new();
    f.insert(
        IMAGE.to_string(),
        Feature {
            dtype: "image".into(),
            shape: vec![u64::from(height), u64::from(width), 3],
            names: json!(["height", "width", "channels"]),
            info: Some(json!({ "is_depth_map": false })),
        },
    );
    f.insert(STATE.into(), plain("float32", &[6], json!(STATE_NAMES)));
    f.insert(ACTION.into(), plain("float32", &[3], json!(ACTION_NAMES)));
    f.insert(EXACT_T.into(), plain("float64", &[1], Value::Null));
    f.insert(
        EXACT_STATE.into(),
        plain("float64", &[6], json!(STATE_NAMES)),
    );
    f.insert(
        EXACT_ACTION.into(),
        plain("float64", &[3], json!(ACTION_NAMES)),
    );
    for (key, dtype) in INDEX_FEATURES {
        f.insert(key.into(), plain(dtype, &[1], Value::Null));
    }
    f
}

/// What a dataset's info says about the parts a demonstration needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The info file, as read.
    pub info: Info,
    /// Mask width and height, pixels (from the image feature's shape).
    pub width: u32,
    /// Mask height, pixels.
    pub height: u32,
    /// Whether the exact float64 features are there (datasets written by redress have
    /// them; without them the float32 values are read).
    pub exact: bool,
}

/// Read `DIR/meta/info.json` and check it describes a demonstration dataset this build
/// reads: the version, the frame rate, the data path template and every needed feature's
/// dtype and shape.
pub fn read_info(dir: &Path) -> Result<Layout, LerobotError> {
    let path = dir.join(INFO_PATH);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        LerobotError::at(
            &path,
            format!("cannot read the dataset's info ({e}); a LeRobot dataset folder holds meta/info.json"),
        )
    })?;
    let info: Info = serde_json::from_str(&text)
        .map_err(|e| LerobotError::at(&path, format!("not LeRobot's info.json: {e}")))?;
    let bad = |m: String| LerobotError::at(&path, m);
    if info.codebase_version != CODEBASE_VERSION {
        return Err(bad(format!(
            "codebase_version is \"{}\", expected \"{CODEBASE_VERSION}\" (the LeRobot dataset format this build reads; LeRobot converts older datasets with lerobot.scripts.convert_dataset_v21_to_v30)",
            info.codebase_version
        )));
    }
    if info.fps == 0 {
        return Err(bad("fps is 0, expected a positive frame rate".into()));
    }
    if info.data_path != DATA_PATH {
        return Err(bad(format!(
            "data_path is \"{}\", expected LeRobot's \"{DATA_PATH}\"",
            info.data_path
        )));
    }
    let feature = |key: &str| -> Result<&Feature, LerobotError> {
        info.features
            .get(key)
            .ok_or_else(|| bad(format!("features has no \"{key}\"")))
    };
    let check = |key: &str, dtype: &str, shape: &[u64]| -> Result<(), LerobotError> {
        let f = feature(key)?;
        if f.dtype != dtype || f.shape != shape {
            return Err(bad(format!(
                "feature \"{key}\" is {} of shape {:?}, expected {dtype} of shape {shape:?}",
                f.dtype, f.shape
            )));
        }
        Ok(())
    };
    let image = feature(IMAGE)?;
    let (height, width) = match (image.dtype.as_str(), image.shape.as_slice()) {
        ("image", &[h, w, 3]) if h > 0 && w > 0 && h <= 1 << 16 && w <= 1 << 16 => (h, w),
        _ => {
            return Err(bad(format!(
                "feature \"{IMAGE}\" is {} of shape {:?}, expected image of shape [height, width, 3] (a video feature is not read: this build embeds the masks as PNG images)",
                image.dtype, image.shape
            )));
        }
    };
    check(STATE, "float32", &[6])?;
    check(ACTION, "float32", &[3])?;
    for (key, dtype) in INDEX_FEATURES {
        check(key, dtype, &[1])?;
    }
    let exact = [EXACT_T, EXACT_STATE, EXACT_ACTION]
        .iter()
        .filter(|k| info.features.contains_key(**k))
        .count();
    if exact != 0 && exact != 3 {
        return Err(bad(format!(
            "features has some of \"{EXACT_T}\", \"{EXACT_STATE}\", \"{EXACT_ACTION}\" but not all three"
        )));
    }
    if exact == 3 {
        check(EXACT_T, "float64", &[1])?;
        check(EXACT_STATE, "float64", &[6])?;
        check(EXACT_ACTION, "float64", &[3])?;
    }
    Ok(Layout {
        width: width as u32,
        height: height as u32,
        exact: exact == 3,
        info,
    })
}

/// A path template of LeRobot's (`…chunk-{chunk_index:03d}/file-{file_index:03d}…`) filled in.
pub fn chunk_file(template: &str, chunk: u64, file: u64) -> String {
    template
        .replace("{chunk_index:03d}", &format!("{chunk:03}"))
        .replace("{file_index:03d}", &format!("{file:03}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_templates_are_filled_as_python_formats_them() {
        assert_eq!(
            chunk_file(DATA_PATH, 0, 7),
            "data/chunk-000/file-007.parquet"
        );
        assert_eq!(
            chunk_file(EPISODES_PATH, 12, 0),
            "meta/episodes/chunk-012/file-000.parquet"
        );
    }
}
