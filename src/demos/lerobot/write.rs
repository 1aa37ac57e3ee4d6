//! Writing demonstrations as a LeRobot dataset: the frames, the episode and task metadata,
//! the statistics and `meta/info.json`, as `LeRobotDataset.create` → `add_frame` →
//! `save_episode` → `finalize` leaves them (one row group per episode, Snappy).

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use arrow_array::{
    ArrayRef, Float32Array, Float64Array, Int64Array, RecordBatch, StringArray, UInt64Array,
};
use serde_json::{Map, Value, json};
use skills::detach::scratch::Episode;
use std::sync::Arc;

use super::info::{
    self, ACTION, CHUNKS_SIZE, CODEBASE_VERSION, DATA_FILES_SIZE_MB, DATA_PATH, EPISODES_PATH,
    EXACT_ACTION, EXACT_STATE, EXACT_T, IMAGE, INDEX_FEATURES, Info, STATE, VIDEO_FILES_SIZE_MB,
};
use super::parquet_io::{self, batch, write_table};
use super::stats::{self, Stats};
use super::{LerobotError, image};

/// Where the tasks are, from the dataset's folder.
pub const TASKS_PATH: &str = "meta/tasks.parquet";
/// Where the statistics are.
pub const STATS_PATH: &str = "meta/stats.json";
/// Where the demonstration file's own metadata is kept (LeRobot reads no such file and
/// ignores it).
pub const REDRESS_PATH: &str = "meta/redress.json";

/// The episode metadata's columns of redress's own (scenario, seed, expert, period, ERL).
pub const EPISODE_FIELDS: [&str; 5] = [
    "redress/scenario",
    "redress/seed",
    "redress/expert",
    "redress/period_s",
    "redress/erl_mm",
];

/// The task of an episode in `scenario`: LeRobot conditions a policy on its task, and the
/// table of Table I trains one policy per substrate.
pub fn task(scenario: &str) -> String {
    format!("scratch the tape's end loose with the nail ({scenario})")
}

/// What was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// Episodes written.
    pub episodes: usize,
    /// Frames written, all episodes.
    pub frames: usize,
    /// Data files written.
    pub data_files: usize,
    /// Bytes written, every file together.
    pub bytes: u64,
}

/// Write `episodes` (with their file's `meta`) as a LeRobot dataset in the folder `dir`,
/// which must not exist or be empty: a dataset is never overwritten.
pub fn export(
    dir: &Path,
    episodes: &[Episode],
    meta: &BTreeMap<String, String>,
) -> Result<Exported, LerobotError> {
    export_with(dir, episodes, meta, DATA_FILES_SIZE_MB * 1024 * 1024)
}

/// One episode's frames, checked and converted.
struct Frames {
    pngs: Vec<Vec<u8>>,
    t: Vec<f64>,
    state: Vec<f64>,
    action: Vec<f64>,
    set: [u64; 3],
}

/// The common frame rate and mask size of `episodes`, or what is wrong.
fn common_format(dir: &Path, episodes: &[Episode]) -> Result<(u32, u32, u32), LerobotError> {
    let bad = |m: String| LerobotError::at(dir, m);
    let Some(first) = episodes.first() else {
        return Err(bad("no demonstrations to export".into()));
    };
    let fps = (1.0 / first.period_s).round();
    // NaN and non-positive steps fail the first test.
    let positive = first.period_s > 0.0;
    if !positive || fps < 1.0 || (fps * first.period_s - 1.0).abs() > 1e-9 {
        return Err(bad(format!(
            "episode 0's policy step is {} s: LeRobot's frame rate is a whole number of frames per second",
            first.period_s
        )));
    }
    let step0 = first
        .steps
        .first()
        .ok_or_else(|| bad("episode 0 has no steps".into()))?;
    let (w, h) = (step0.tape.width, step0.tape.height);
    for (e, ep) in episodes.iter().enumerate() {
        if ep.period_s != first.period_s {
            return Err(bad(format!(
                "episode {e}'s policy step is {} s but episode 0's {} s: a dataset has one frame rate",
                ep.period_s, first.period_s
            )));
        }
        if ep.steps.is_empty() {
            return Err(bad(format!("episode {e} has no steps")));
        }
        for (s, st) in ep.steps.iter().enumerate() {
            for (what, m) in [("tape", &st.tape), ("fingertip", &st.fingertip)] {
                if (m.width, m.height) != (w, h) {
                    return Err(bad(format!(
                        "episode {e} step {s}: the {what} mask is {}×{}, episode 0's {w}×{h}: a dataset has one image size",
                        m.width, m.height
                    )));
                }
            }
        }
    }
    Ok((fps as u32, w, h))
}

fn frames(dir: &Path, e: usize, ep: &Episode) -> Result<Frames, LerobotError> {
    let mut f = Frames {
        pngs: Vec::with_capacity(ep.steps.len()),
        t: Vec::with_capacity(ep.steps.len()),
        state: Vec::with_capacity(ep.steps.len() * 6),
        action: Vec::with_capacity(ep.steps.len() * 3),
        set: [0; 3],
    };
    for (s, st) in ep.steps.iter().enumerate() {
        let at = |m: String| LerobotError::at(dir, format!("episode {e} step {s}: {m}"));
        let tape = st.tape.decode().map_err(at)?;
        let tip = st.fingertip.decode().map_err(at)?;
        f.set[0] += tape.count() as u64;
        f.set[1] += tip.count() as u64;
        f.pngs.push(image::encode(&tape, &tip).map_err(at)?);
        f.t.push(st.t);
        f.state.extend(st.force.iter().chain(&st.tip));
        f.action.extend(st.action);
    }
    Ok(f)
}

/// Each feature's statistics over frames: the numeric features from their values, the
/// image from its set-pixel counts.
struct FrameStats(Vec<(&'static str, Stats)>);

fn frame_stats(
    f: &Frames,
    index: &[(&'static str, Vec<f64>)],
    pixels_per_frame: u64,
) -> FrameStats {
    let n = f.t.len() as u64;
    let f32s = |v: &[f64]| v.iter().map(|x| f64::from(*x as f32)).collect::<Vec<_>>();
    let mut s = vec![
        (
            IMAGE,
            stats::of_binary_image(f.set, pixels_per_frame * n, n),
        ),
        (STATE, stats::of_vectors(&f32s(&f.state), 6)),
        (ACTION, stats::of_vectors(&f32s(&f.action), 3)),
        (EXACT_T, stats::of_vectors(&f.t, 1)),
        (EXACT_STATE, stats::of_vectors(&f.state, 6)),
        (EXACT_ACTION, stats::of_vectors(&f.action, 3)),
    ];
    for (key, values) in index {
        s.push((key, stats::of_vectors(values, 1)));
    }
    FrameStats(s)
}

/// Write as [`export`], closing a data file for the next once its columns take
/// `file_bytes` in memory (LeRobot closes them at `data_files_size_in_mb`).
pub fn export_with(
    dir: &Path,
    episodes: &[Episode],
    meta: &BTreeMap<String, String>,
    file_bytes: u64,
) -> Result<Exported, LerobotError> {
    let (fps, width, height) = common_format(dir, episodes)?;
    prepare_dir(dir)?;
    let pixels = u64::from(width) * u64::from(height);

    let mut tasks: Vec<String> = Vec::new();
    let mut data_files: Vec<Vec<RecordBatch>> = vec![Vec::new()];
    let mut file_size = 0u64;
    let mut rows: Vec<EpisodeRow> = Vec::with_capacity(episodes.len());
    let mut all = Frames {
        pngs: Vec::new(),
        t: Vec::new(),
        state: Vec::new(),
        action: Vec::new(),
        set: [0; 3],
    };
    let mut all_index: Vec<(&'static str, Vec<f64>)> = INDEX_FEATURES
        .iter()
        .map(|(k, _)| (*k, Vec::new()))
        .collect();
    let mut total = 0usize;
    for (e, ep) in episodes.iter().enumerate() {
        let f = frames(dir, e, ep)?;
        let n = f.t.len();
        let task_name = task(&ep.scenario);
        let task_index = match tasks.iter().position(|t| *t == task_name) {
            Some(i) => i,
            None => {
                tasks.push(task_name.clone());
                tasks.len() - 1
            }
        };
        let frame_index: Vec<i64> = (0..n as i64).collect();
        let index: Vec<i64> = (total as i64..(total + n) as i64).collect();
        // LeRobot's add_frame: timestamp = frame_index / fps.
        let timestamp: Vec<f32> = frame_index
            .iter()
            .map(|i| (*i as f64 / f64::from(fps)) as f32)
            .collect();
        let index_values: Vec<(&'static str, Vec<f64>)> = vec![
            (
                "timestamp",
                timestamp.iter().map(|v| f64::from(*v)).collect(),
            ),
            (
                "frame_index",
                frame_index.iter().map(|v| *v as f64).collect(),
            ),
            ("episode_index", vec![e as f64; n]),
            ("index", index.iter().map(|v| *v as f64).collect()),
            ("task_index", vec![task_index as f64; n]),
        ];
        let ep_stats = frame_stats(&f, &index_values, pixels);
        let columns: Vec<(String, ArrayRef)> = vec![
            (IMAGE.into(), parquet_io::images(f.pngs.clone())),
            (
                STATE.into(),
                parquet_io::fixed_f32(f.state.iter().map(|v| *v as f32).collect(), 6),
            ),
            (
                ACTION.into(),
                parquet_io::fixed_f32(f.action.iter().map(|v| *v as f32).collect(), 3),
            ),
            (EXACT_T.into(), Arc::new(Float64Array::from(f.t.clone()))),
            (
                EXACT_STATE.into(),
                parquet_io::fixed_f64(f.state.clone(), 6),
            ),
            (
                EXACT_ACTION.into(),
                parquet_io::fixed_f64(f.action.clone(), 3),
            ),
            ("timestamp".into(), Arc::new(Float32Array::from(timestamp))),
            (
                "frame_index".into(),
                Arc::new(Int64Array::from(frame_index)),
            ),
            (
                "episode_index".into(),
                Arc::new(Int64Array::from(vec![e as i64; n])),
            ),
            ("index".into(), Arc::new(Int64Array::from(index))),
            (
                "task_index".into(),
                Arc::new(Int64Array::from(vec![task_index as i64; n])),
            ),
        ];
        let data_path = dir.join(info::chunk_file(DATA_PATH, 0, 0));
        let b = batch(&data_path, columns)?;
        let size = b.get_array_memory_size() as u64;
        if file_size > 0 && file_size + size > file_bytes {
            data_files.push(Vec::new());
            file_size = 0;
        }
        file_size += size;
        let file_no = data_files.len() - 1;
        data_files[file_no].push(b);
        rows.push(EpisodeRow {
            task: task_name,
            length: n,
            file: file_no,
            from: total,
            stats: ep_stats,
        });
        total += n;
        all.t.extend(&f.t);
        all.state.extend(&f.state);
        all.action.extend(&f.action);
        for c in 0..3 {
            all.set[c] += f.set[c];
        }
        for ((_, into), (_, from)) in all_index.iter_mut().zip(index_values) {
            into.extend(from);
        }
    }

    let mut bytes = 0u64;
    for (i, batches) in data_files.iter().enumerate() {
        let (chunk, file) = chunk_and_file(i);
        let path = dir.join(info::chunk_file(DATA_PATH, chunk, file));
        bytes += write_table(&path, batches, HashMap::new())?;
    }
    bytes += write_episodes(dir, episodes, &rows)?;
    bytes += write_tasks(dir, &tasks)?;

    let global = frame_stats(&all, &all_index, pixels);
    let mut stats_json = Map::new();
    for (key, s) in &global.0 {
        stats_json.insert((*key).to_string(), s.to_json());
    }
    bytes += write_json(&dir.join(STATS_PATH), &Value::Object(stats_json))?;
    let info = Info {
        codebase_version: CODEBASE_VERSION.into(),
        robot_type: Some("redress_nail".into()),
        total_episodes: episodes.len() as u64,
        total_frames: total as u64,
        total_tasks: tasks.len() as u64,
        chunks_size: CHUNKS_SIZE,
        data_files_size_in_mb: DATA_FILES_SIZE_MB,
        video_files_size_in_mb: VIDEO_FILES_SIZE_MB,
        fps,
        splits: BTreeMap::from([("train".to_string(), format!("0:{}", episodes.len()))]),
        data_path: DATA_PATH.into(),
        video_path: None,
        features: info::demo_features(width, height),
    };
    bytes += write_json(&dir.join(info::INFO_PATH), &info)?;
    bytes += write_json(
        &dir.join(REDRESS_PATH),
        &json!({
            "what": "redress demonstrations (redress demos export --lerobot)",
            "redress": env!("CARGO_PKG_VERSION"),
            "metadata": meta,
        }),
    )?;
    Ok(Exported {
        episodes: episodes.len(),
        frames: total,
        data_files: data_files.len(),
        bytes,
    })
}

/// Data file `i`'s chunk and file numbers (LeRobot's `update_chunk_file_indices`).
fn chunk_and_file(i: usize) -> (u64, u64) {
    (i as u64 / CHUNKS_SIZE, i as u64 % CHUNKS_SIZE)
}

/// `dir` made, or found empty.
fn prepare_dir(dir: &Path) -> Result<(), LerobotError> {
    if let Ok(mut entries) = std::fs::read_dir(dir) {
        if entries.next().is_some() {
            return Err(LerobotError::at(
                dir,
                "already exists and is not empty: name a new folder (a dataset is never overwritten)",
            ));
        }
        return Ok(());
    }
    if std::fs::symlink_metadata(dir).is_ok() {
        return Err(LerobotError::at(dir, "exists and is not a folder"));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| LerobotError::at(dir, format!("cannot create the folder: {e}")))
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<u64, LerobotError> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(|e| LerobotError::at(d, e.to_string()))?;
    }
    let mut text =
        serde_json::to_string_pretty(value).map_err(|e| LerobotError::at(path, e.to_string()))?;
    text.push('\n');
    crate::output_file::write_new_file(path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| LerobotError::at(path, e.to_string()))?;
    Ok(text.len() as u64)
}

struct EpisodeRow {
    task: String,
    length: usize,
    file: usize,
    from: usize,
    stats: FrameStats,
}

/// `meta/episodes/chunk-000/file-000.parquet`: one row per episode, the columns of
/// LeRobot's `save_episode` in its order, then redress's own.
fn write_episodes(
    dir: &Path,
    episodes: &[Episode],
    rows: &[EpisodeRow],
) -> Result<u64, LerobotError> {
    let path = dir.join(info::chunk_file(EPISODES_PATH, 0, 0));
    let i64s = |f: &dyn Fn(usize, &EpisodeRow) -> i64| -> ArrayRef {
        Arc::new(Int64Array::from(
            rows.iter()
                .enumerate()
                .map(|(i, r)| f(i, r))
                .collect::<Vec<_>>(),
        ))
    };
    let mut cols: Vec<(String, ArrayRef)> = vec![
        ("episode_index".into(), i64s(&|i, _| i as i64)),
        (
            "tasks".into(),
            parquet_io::string_lists(
                &rows
                    .iter()
                    .map(|r| vec![r.task.clone()])
                    .collect::<Vec<_>>(),
            ),
        ),
        ("length".into(), i64s(&|_, r| r.length as i64)),
        (
            "data/chunk_index".into(),
            i64s(&|_, r| chunk_and_file(r.file).0 as i64),
        ),
        (
            "data/file_index".into(),
            i64s(&|_, r| chunk_and_file(r.file).1 as i64),
        ),
        ("dataset_from_index".into(), i64s(&|_, r| r.from as i64)),
        (
            "dataset_to_index".into(),
            i64s(&|_, r| (r.from + r.length) as i64),
        ),
    ];
    if let Some(first) = rows.first() {
        for (k, (key, s)) in first.stats.0.iter().enumerate() {
            let per_episode: Vec<&Stats> = rows.iter().map(|r| &r.stats.0[k].1).collect();
            for (j, (stat, _)) in s.values.iter().enumerate() {
                if j == 4 {
                    cols.push(count_column(key, &per_episode));
                }
                let values: Vec<Vec<f64>> =
                    per_episode.iter().map(|p| p.values[j].1.clone()).collect();
                cols.push((
                    format!("stats/{key}/{stat}"),
                    parquet_io::nested_f64(&values, &s.shape),
                ));
            }
        }
    }
    cols.push(("meta/episodes/chunk_index".into(), i64s(&|_, _| 0)));
    cols.push(("meta/episodes/file_index".into(), i64s(&|_, _| 0)));
    let [scenario, seed, expert, period, erl] = EPISODE_FIELDS;
    cols.push((
        scenario.into(),
        Arc::new(StringArray::from_iter_values(
            episodes.iter().map(|e| &e.scenario),
        )),
    ));
    cols.push((
        seed.into(),
        Arc::new(UInt64Array::from_iter_values(
            episodes.iter().map(|e| e.seed),
        )),
    ));
    cols.push((
        expert.into(),
        Arc::new(StringArray::from_iter_values(
            episodes.iter().map(|e| &e.expert),
        )),
    ));
    cols.push((
        period.into(),
        Arc::new(Float64Array::from_iter_values(
            episodes.iter().map(|e| e.period_s),
        )),
    ));
    cols.push((
        erl.into(),
        Arc::new(Float64Array::from_iter_values(
            episodes.iter().map(|e| e.erl_mm),
        )),
    ));
    let b = batch(&path, cols)?;
    write_table(&path, &[b], HashMap::new())
}

/// The `stats/<key>/count` column: `[frames]` per episode, as numpy's `np.array([count])`.
fn count_column(key: &str, per_episode: &[&Stats]) -> (String, ArrayRef) {
    let counts: Vec<Vec<i64>> = per_episode.iter().map(|s| vec![s.count as i64]).collect();
    (
        format!("stats/{key}/count"),
        parquet_io::nested_i64(&counts, &[1]),
    )
}

/// `meta/tasks.parquet`: pandas' frame of `task_index` indexed by `task`, with the pandas
/// metadata that makes `pd.read_parquet` give the task strings back as its index (LeRobot
/// looks tasks up by index label).
fn write_tasks(dir: &Path, tasks: &[String]) -> Result<u64, LerobotError> {
    let path = dir.join(TASKS_PATH);
    let b = batch(
        &path,
        vec![
            (
                "task_index".into(),
                Arc::new(Int64Array::from_iter_values(0..tasks.len() as i64)),
            ),
            (
                "task".into(),
                Arc::new(StringArray::from_iter_values(tasks)),
            ),
        ],
    )?;
    let pandas = json!({
        "index_columns": ["task"],
        "column_indexes": [{
            "name": null, "field_name": null, "pandas_type": "unicode",
            "numpy_type": "object", "metadata": {"encoding": "UTF-8"}
        }],
        "columns": [
            {"name": "task_index", "field_name": "task_index", "pandas_type": "int64",
             "numpy_type": "int64", "metadata": null},
            {"name": "task", "field_name": "task", "pandas_type": "unicode",
             "numpy_type": "object", "metadata": null}
        ],
        "creator": {"library": "redress", "version": env!("CARGO_PKG_VERSION")},
        "pandas_version": "2.2.3"
    });
    write_table(
        &path,
        &[b],
        HashMap::from([("pandas".to_string(), pandas.to_string())]),
    )
}
