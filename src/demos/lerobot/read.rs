//! Reading a LeRobot dataset back into demonstrations, checking on the way what LeRobot's
//! loader relies on: the info's schema and totals, the episodes' frame ranges, every
//! frame's `index`, `episode_index` and `frame_index`, and the images' size.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hal::Vec3;
use skills::detach::scratch::{DemoStep, Episode, Observation};

use super::info::{
    self, ACTION, DATA_PATH, EXACT_ACTION, EXACT_STATE, EXACT_T, IMAGE, STATE, read_info,
};
use super::parquet_io::{Columns, read_table};
use super::write::{EPISODE_FIELDS, REDRESS_PATH, TASKS_PATH};
use super::{LerobotError, image};

/// One row of the episode metadata.
struct EpisodeMeta {
    length: usize,
    from: usize,
    chunk: u64,
    file: u64,
    task: Option<String>,
    fields: Option<(String, u64, String, f64, f64)>,
}

/// The episode metadata files, `meta/episodes/chunk-*/file-*.parquet`, in order.
fn episode_files(dir: &Path) -> Result<Vec<PathBuf>, LerobotError> {
    let root = dir.join("meta/episodes");
    let list = |d: &Path| -> Result<Vec<PathBuf>, LerobotError> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(d)
            .map_err(|e| {
                LerobotError::at(
                    d,
                    format!("cannot list the episode metadata ({e}); expected meta/episodes/chunk-000/file-000.parquet"),
                )
            })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        v.sort();
        Ok(v)
    };
    let mut files = Vec::new();
    for chunk in list(&root)?.into_iter().filter(|p| p.is_dir()) {
        files.extend(
            list(&chunk)?
                .into_iter()
                .filter(|p| p.extension().is_some_and(|e| e == "parquet")),
        );
    }
    if files.is_empty() {
        return Err(LerobotError::at(
            &root,
            "holds no episode metadata; expected chunk-000/file-000.parquet",
        ));
    }
    Ok(files)
}

fn read_episode_meta(dir: &Path) -> Result<Vec<EpisodeMeta>, LerobotError> {
    let mut out: Vec<EpisodeMeta> = Vec::new();
    for path in episode_files(dir)? {
        for b in read_table(&path)? {
            let c = Columns {
                path: &path,
                batch: &b,
            };
            let index = c.i64s("episode_index")?;
            let length = c.i64s("length")?;
            let from = c.i64s("dataset_from_index")?;
            let to = c.i64s("dataset_to_index")?;
            let chunk = c.u64s("data/chunk_index")?;
            let file = c.u64s("data/file_index")?;
            let tasks = if c.has("tasks") {
                Some(task_lists(&c)?)
            } else {
                None
            };
            let fields = if EPISODE_FIELDS.iter().all(|f| c.has(f)) {
                let [s, seed, x, p, erl] = EPISODE_FIELDS;
                Some((
                    c.strings(s)?,
                    c.u64s(seed)?,
                    c.strings(x)?,
                    c.f64s(p)?,
                    c.f64s(erl)?,
                ))
            } else {
                None
            };
            for r in 0..b.num_rows() {
                let e = out.len();
                let at = |m: String| LerobotError::at(&path, format!("episode row {r}: {m}"));
                if index[r] != e as i64 {
                    return Err(at(format!(
                        "episode_index is {}, expected {e} (episodes in order from 0)",
                        index[r]
                    )));
                }
                let expected_from = out.last().map_or(0, |m| m.from + m.length);
                if from[r] != expected_from as i64 || to[r] - from[r] != length[r] || length[r] < 1
                {
                    return Err(at(format!(
                        "frames {}..{} with length {}, expected frames from {expected_from} on, as many as its length (≥ 1)",
                        from[r], to[r], length[r]
                    )));
                }
                out.push(EpisodeMeta {
                    length: length[r] as usize,
                    from: from[r] as usize,
                    chunk: chunk[r],
                    file: file[r],
                    task: tasks.as_ref().and_then(|t| t[r].first().cloned()),
                    fields: fields.as_ref().map(|(s, seed, x, p, erl)| {
                        (s[r].clone(), seed[r], x[r].clone(), p[r], erl[r])
                    }),
                });
            }
        }
    }
    Ok(out)
}

/// The `tasks` column: a list of task strings per episode.
fn task_lists(c: &Columns<'_>) -> Result<Vec<Vec<String>>, LerobotError> {
    use arrow_array::Array;
    use arrow_array::cast::AsArray;
    let col = c
        .batch
        .column_by_name("tasks")
        .ok_or_else(|| LerobotError::at(c.path, "has no column \"tasks\""))?;
    let bad = || {
        LerobotError::at(
            c.path,
            format!(
                "column \"tasks\": is {}, expected a list of strings",
                col.data_type()
            ),
        )
    };
    let list = col.as_list_opt::<i32>().ok_or_else(bad)?;
    (0..list.len())
        .map(|i| {
            let v = list.value(i);
            let s = v.as_string_opt::<i32>().ok_or_else(bad)?;
            Ok(s.iter()
                .map(|t| t.unwrap_or_default().to_string())
                .collect())
        })
        .collect()
}

/// Read the LeRobot dataset in `dir` back into demonstrations, with the metadata of the
/// demonstration file it was exported from (empty for a dataset made elsewhere).
///
/// A dataset made elsewhere with the same features reads too: without the exact
/// `redress.*` features the float32 values are taken, without the `redress/*` episode
/// columns each episode's scenario is its task, its seed its index, its expert
/// `lerobot`, its policy step 1/fps and its ERL 0.
pub fn import(dir: &Path) -> Result<(Vec<Episode>, BTreeMap<String, String>), LerobotError> {
    let layout = read_info(dir)?;
    let info_path = dir.join(info::INFO_PATH);
    let metas = read_episode_meta(dir)?;
    let frames: usize = metas.iter().map(|m| m.length).sum();
    if metas.len() as u64 != layout.info.total_episodes || frames as u64 != layout.info.total_frames
    {
        return Err(LerobotError::at(
            &info_path,
            format!(
                "total_episodes {} and total_frames {}, but the episode metadata holds {} episodes of {frames} frames",
                layout.info.total_episodes,
                layout.info.total_frames,
                metas.len()
            ),
        ));
    }
    let tasks = read_tasks(dir, layout.info.total_tasks)?;

    let mut episodes: Vec<Episode> = metas
        .iter()
        .enumerate()
        .map(|(e, m)| {
            let (scenario, seed, expert, period_s, erl_mm) = m.fields.clone().unwrap_or((
                m.task.clone().unwrap_or_default(),
                e as u64,
                "lerobot".into(),
                1.0 / f64::from(layout.info.fps),
                0.0,
            ));
            Episode {
                scenario,
                seed,
                expert,
                period_s,
                erl_mm,
                steps: Vec::with_capacity(m.length),
            }
        })
        .collect();

    // The data files in the order the episodes name them; each read once.
    let mut files: Vec<(u64, u64)> = Vec::new();
    for m in &metas {
        if files.last() != Some(&(m.chunk, m.file)) {
            files.push((m.chunk, m.file));
        }
    }
    let mut next = 0usize; // the next frame's global index
    let mut episode = 0usize;
    for (chunk, file) in files {
        let path = dir.join(info::chunk_file(DATA_PATH, chunk, file));
        for b in read_table(&path)? {
            let c = Columns {
                path: &path,
                batch: &b,
            };
            let index = c.i64s("index")?;
            let ep_index = c.i64s("episode_index")?;
            let frame_index = c.i64s("frame_index")?;
            let task_index = c.i64s("task_index")?;
            let pngs = c.image_bytes(IMAGE)?;
            let (t, state, action) = if layout.exact {
                (
                    c.f64s(EXACT_T)?,
                    c.vectors(EXACT_STATE, 6)?,
                    c.vectors(EXACT_ACTION, 3)?,
                )
            } else {
                (
                    c.f64s("timestamp")?,
                    c.vectors(STATE, 6)?,
                    c.vectors(ACTION, 3)?,
                )
            };
            for r in 0..b.num_rows() {
                let at =
                    |m: String| LerobotError::at(&path, format!("frame {next} (row {r}): {m}"));
                while episode < metas.len() && next >= metas[episode].from + metas[episode].length {
                    episode += 1;
                }
                let Some(m) = metas.get(episode) else {
                    return Err(at(format!(
                        "beyond the {frames} frames the episode metadata holds"
                    )));
                };
                if (m.chunk, m.file) != (chunk, file) {
                    return Err(at(format!(
                        "belongs to episode {episode}, whose metadata puts it in {}",
                        info::chunk_file(DATA_PATH, m.chunk, m.file)
                    )));
                }
                if index[r] != next as i64
                    || ep_index[r] != episode as i64
                    || frame_index[r] != (next - m.from) as i64
                {
                    return Err(at(format!(
                        "index {}, episode_index {}, frame_index {}; expected {next}, {episode}, {}",
                        index[r],
                        ep_index[r],
                        frame_index[r],
                        next - m.from
                    )));
                }
                if task_index[r] < 0 || task_index[r] as usize >= tasks.len().max(1) {
                    return Err(at(format!(
                        "task_index {} is not one of the {} tasks of {TASKS_PATH}",
                        task_index[r],
                        tasks.len()
                    )));
                }
                let (tape, fingertip) = image::decode(pngs[r], layout.width, layout.height)
                    .map_err(|e| at(format!("{IMAGE}: {e}")))?;
                let v3 = |v: &[f64], i: usize| Vec3::new(v[i], v[i + 1], v[i + 2]);
                let obs = Observation {
                    t: t[r],
                    force: v3(&state, r * 6),
                    tip: v3(&state, r * 6 + 3),
                    tape,
                    fingertip,
                };
                episodes[episode]
                    .steps
                    .push(DemoStep::new(&obs, v3(&action, r * 3)));
                next += 1;
            }
        }
    }
    if next != frames {
        return Err(LerobotError::at(
            &dir.join("data"),
            format!("holds {next} frames, the episode metadata {frames}"),
        ));
    }
    Ok((episodes, read_redress_meta(dir)?))
}

/// `meta/tasks.parquet`'s tasks by index (checked to be 0, 1, …).
fn read_tasks(dir: &Path, total: u64) -> Result<Vec<String>, LerobotError> {
    let path = dir.join(TASKS_PATH);
    if total == 0 && !path.exists() {
        return Ok(Vec::new());
    }
    let mut tasks = Vec::new();
    for b in read_table(&path)? {
        let c = Columns {
            path: &path,
            batch: &b,
        };
        let index = c.i64s("task_index")?;
        let names = c.strings("task")?;
        for (i, name) in index.into_iter().zip(names) {
            if i != tasks.len() as i64 {
                return Err(LerobotError::at(
                    &path,
                    format!("task_index {i} where {} was expected", tasks.len()),
                ));
            }
            tasks.push(name);
        }
    }
    if tasks.len() as u64 != total {
        return Err(LerobotError::at(
            &path,
            format!(
                "holds {} tasks, meta/info.json's total_tasks is {total}",
                tasks.len()
            ),
        ));
    }
    Ok(tasks)
}

/// The demonstration file's metadata kept in `meta/redress.json`, if there is one.
fn read_redress_meta(dir: &Path) -> Result<BTreeMap<String, String>, LerobotError> {
    let path = dir.join(REDRESS_PATH);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(BTreeMap::new());
    };
    #[derive(serde::Deserialize)]
    struct Kept {
        metadata: BTreeMap<String, String>,
    }
    serde_json::from_str::<Kept>(&text)
        .map(|k| k.metadata)
        .map_err(|e| LerobotError::at(&path, format!("not redress's metadata: {e}")))
}
