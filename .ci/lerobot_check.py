#!/usr/bin/env python3
"""An independent check of a LeRobot dataset (codebase_version v3.0), read with pyarrow.

    python3 .ci/lerobot_check.py DIR

Written from LeRobot's documented schema, not from redress's writer: `meta/info.json`
(lerobot/datasets/utils.py `DatasetInfo`), the features' Arrow types as Hugging Face
`datasets` stores them (feature_utils.py `get_hf_features_from_features`: an `image` is a
struct of PNG `bytes` and `path`, shape (1,) a plain value, shape (d,) a fixed-size list),
the per-frame index columns (`DEFAULT_FEATURES`), the episode metadata
(`meta/episodes/chunk-XXX/file-XXX.parquet`: frame ranges and data files), the tasks
(`meta/tasks.parquet`, a pandas frame indexed by task) and `meta/stats.json`. Needs
pyarrow and numpy (`pip install pyarrow numpy`); with Hugging Face `datasets`, pandas and
Pillow installed too it also loads the dataset the way LeRobot's loader does. The
`lerobot` package itself pulls GPU torch wheels, so it is not used. Prints every problem found and exits 1 if there is one, else
prints what the dataset holds and exits 0.
"""

import glob
import json
import os
import struct
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

CODEBASE_VERSION = "v3.0"
DEFAULT_FEATURES = {
    "timestamp": "float32",
    "frame_index": "int64",
    "episode_index": "int64",
    "index": "int64",
    "task_index": "int64",
}
INFO_KEYS = [
    "codebase_version", "fps", "features", "total_episodes", "total_frames", "total_tasks",
    "chunks_size", "data_files_size_in_mb", "video_files_size_in_mb", "data_path",
    "video_path", "splits",
]
EPISODE_COLUMNS = [
    "episode_index", "tasks", "length", "data/chunk_index", "data/file_index",
    "dataset_from_index", "dataset_to_index", "meta/episodes/chunk_index",
    "meta/episodes/file_index",
]
STATS = ["min", "max", "mean", "std", "count"]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Check:
    def __init__(self):
        self.problems = []
        self.passed = 0

    def that(self, ok, message):
        if ok:
            self.passed += 1
        else:
            self.problems.append(message)
        return ok


def arrow_type(ft):
    """The Arrow type `datasets` gives a LeRobot feature (None for video: not in parquet)."""
    dtype, shape = ft["dtype"], tuple(ft["shape"])
    if dtype == "video":
        return None
    if dtype == "image":
        return pa.struct([("bytes", pa.binary()), ("path", pa.string())])
    value = pa.string() if dtype == "string" else pa.from_numpy_dtype(np.dtype(dtype))
    if shape == (1,):
        return value
    if len(shape) == 1:
        return pa.list_(value, shape[0])
    t = value
    for d in reversed(shape):  # Array2D..5D store nested fixed lists
        t = pa.list_(t, d)
    return t


def same_type(a, b):
    # Field names and nullability of list items differ between writers; compare structure.
    if pa.types.is_struct(a) and pa.types.is_struct(b):
        return [f.name for f in a] == [f.name for f in b] and all(
            same_type(x.type, y.type) for x, y in zip(a, b)
        )
    if pa.types.is_fixed_size_list(a) and pa.types.is_fixed_size_list(b):
        return a.list_size == b.list_size and same_type(a.value_type, b.value_type)
    return a == b


def check_info(c, root):
    path = os.path.join(root, "meta/info.json")
    if not c.that(os.path.isfile(path), f"{path}: missing"):
        return None
    with open(path) as f:
        info = json.load(f)
    for k in INFO_KEYS:
        c.that(k in info, f"{path}: no key {k!r}")
    c.that(info.get("codebase_version") == CODEBASE_VERSION,
           f"{path}: codebase_version {info.get('codebase_version')!r}, expected {CODEBASE_VERSION!r}")
    c.that(isinstance(info.get("fps"), int) and info["fps"] > 0, f"{path}: fps must be a positive int")
    c.that(info.get("data_path") == "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
           f"{path}: data_path {info.get('data_path')!r} is not LeRobot's default")
    features = info.get("features", {})
    for k, dtype in DEFAULT_FEATURES.items():
        ft = features.get(k)
        c.that(ft is not None and ft["dtype"] == dtype and list(ft["shape"]) == [1],
               f"{path}: feature {k!r} must be {dtype} of shape [1], is {ft}")
    for k, ft in features.items():
        c.that("/" not in k, f"{path}: feature name {k!r} contains '/'")
        c.that({"dtype", "shape", "names"} <= set(ft), f"{path}: feature {k!r} lacks dtype/shape/names")
        c.that(isinstance(ft.get("shape"), list) and all(isinstance(d, int) and d > 0 for d in ft["shape"]),
               f"{path}: feature {k!r} shape {ft.get('shape')} is not a list of positive ints")
        if ft.get("dtype") in ("image", "video"):
            c.that(len(ft["shape"]) == 3 and ft["names"] == ["height", "width", "channels"],
                   f"{path}: camera {k!r} must be shape [H, W, C] named height/width/channels")
            c.that(ft["shape"][2] in (1, 3), f"{path}: camera {k!r} has {ft['shape'][2]} channels")
    c.that(info.get("splits", {}).get("train") == f"0:{info.get('total_episodes')}",
           f"{path}: splits.train {info.get('splits')} is not 0:total_episodes")
    return info


def png_size(data):
    if data[:8] != PNG_SIGNATURE or data[12:16] != b"IHDR":
        return None
    width, height, _depth, color = struct.unpack(">IIBB", data[16:26])
    channels = {0: 1, 2: 3, 3: 3, 4: 2, 6: 4}.get(color)
    return height, width, channels


def check_data(c, root, info):
    files = sorted(glob.glob(os.path.join(root, "data/chunk-*/file-*.parquet")))
    c.that(files, f"{root}/data: no chunk-XXX/file-XXX.parquet")
    features = info["features"]
    expected = {k: arrow_type(ft) for k, ft in features.items() if ft["dtype"] != "video"}
    tables = {}
    for f in files:
        t = pq.read_table(f)
        rel = os.path.relpath(f, root)
        tables[rel] = t
        c.that(set(t.column_names) == set(expected),
               f"{rel}: columns {sorted(t.column_names)} differ from the features {sorted(expected)}")
        for name in t.column_names:
            if name in expected:
                c.that(same_type(t.schema.field(name).type, expected[name]),
                       f"{rel}: column {name!r} is {t.schema.field(name).type}, the feature needs {expected[name]}")
            c.that(t.column(name).null_count == 0, f"{rel}: column {name!r} has nulls")
        for k, ft in features.items():
            if ft["dtype"] == "image" and k in t.column_names:
                col = t.column(k).combine_chunks()
                shapes = {png_size(b.as_py()) for b in col.field("bytes")}
                c.that(shapes == {tuple(ft["shape"])},
                       f"{rel}: images of {k!r} are {shapes}, the feature says {tuple(ft['shape'])}")
    return tables


def check_index(c, info, tables):
    cols = {k: np.concatenate([t.column(k).to_numpy() for t in tables.values()])
            for k in DEFAULT_FEATURES}
    n = len(cols["index"])
    c.that(n == info["total_frames"], f"data: {n} frames, info.json's total_frames {info['total_frames']}")
    c.that(np.array_equal(cols["index"], np.arange(n)), "data: index is not 0, 1, … across the files in order")
    ep = cols["episode_index"]
    c.that(np.all(np.diff(ep) >= 0) and np.all(np.diff(ep) <= 1) and (n == 0 or ep[0] == 0),
           "data: episode_index does not run 0, 1, … in order")
    episodes = len(np.unique(ep))
    c.that(episodes == info["total_episodes"],
           f"data: {episodes} episodes, info.json's total_episodes {info['total_episodes']}")
    starts = np.r_[0, np.nonzero(np.diff(ep))[0] + 1]
    expected_fi = np.arange(n) - np.repeat(starts, np.diff(np.r_[starts, n]))
    c.that(np.array_equal(cols["frame_index"], expected_fi), "data: frame_index does not restart at 0 in every episode")
    ts = cols["timestamp"].astype(np.float64)
    c.that(np.allclose(ts, cols["frame_index"] / info["fps"], atol=1e-4),
           "data: timestamp is not frame_index / fps (LeRobot's tolerance 1e-4 s)")
    ti = cols["task_index"]
    c.that(np.all((ti >= 0) & (ti < info["total_tasks"])), "data: task_index outside 0..total_tasks")
    return cols


def check_episodes(c, root, info, tables, cols):
    files = sorted(glob.glob(os.path.join(root, "meta/episodes/chunk-*/file-*.parquet")))
    if not c.that(files, f"{root}/meta/episodes: no chunk-XXX/file-XXX.parquet"):
        return
    t = pa.concat_tables([pq.read_table(f) for f in files], promote_options="default")
    for k in EPISODE_COLUMNS:
        c.that(k in t.column_names, f"meta/episodes: no column {k!r}")
    if not all(k in t.column_names for k in EPISODE_COLUMNS):
        return
    c.that(pa.types.is_list(t.schema.field("tasks").type)
           and pa.types.is_string(t.schema.field("tasks").type.value_type),
           f"meta/episodes: tasks is {t.schema.field('tasks').type}, expected list<string>")
    e = {k: t.column(k).to_numpy() for k in EPISODE_COLUMNS if k != "tasks"}
    m = t.num_rows
    c.that(m == info["total_episodes"], f"meta/episodes: {m} rows, total_episodes {info['total_episodes']}")
    c.that(np.array_equal(e["episode_index"], np.arange(m)), "meta/episodes: episode_index is not 0, 1, …")
    c.that(np.array_equal(e["dataset_to_index"] - e["dataset_from_index"], e["length"]),
           "meta/episodes: dataset_to_index - dataset_from_index != length")
    c.that(m == 0 or (e["dataset_from_index"][0] == 0
                      and np.array_equal(e["dataset_from_index"][1:], e["dataset_to_index"][:-1])),
           "meta/episodes: frame ranges are not contiguous from 0")
    counts = np.bincount(cols["episode_index"], minlength=m)[:m]
    c.that(np.array_equal(counts, e["length"]), "meta/episodes: length differs from the frames of each episode")
    for i in range(m):
        rel = f"data/chunk-{e['data/chunk_index'][i]:03d}/file-{e['data/file_index'][i]:03d}.parquet"
        ok = rel in tables
        if ok:
            idx = tables[rel].column("index").to_numpy()
            ok = e["dataset_from_index"][i] in idx and e["dataset_to_index"][i] - 1 in idx
        c.that(ok, f"meta/episodes: episode {i}'s frames are not in {rel}")
    for k, ft in info["features"].items():
        if ft["dtype"] in ("video", "string"):
            continue
        for s in STATS:
            c.that(f"stats/{k}/{s}" in t.column_names, f"meta/episodes: no column stats/{k}/{s}")
    return t


def check_tasks(c, root, info, episodes):
    path = os.path.join(root, "meta/tasks.parquet")
    if not c.that(os.path.isfile(path), f"{path}: missing"):
        return
    t = pq.read_table(path)
    pandas = t.schema.pandas_metadata or {}
    c.that(pandas.get("index_columns") == ["task"],
           f"meta/tasks.parquet: pandas index is {pandas.get('index_columns')}, LeRobot looks tasks up by a 'task' index")
    c.that(set(t.column_names) == {"task", "task_index"}, f"meta/tasks.parquet: columns {t.column_names}")
    ti = t.column("task_index").to_numpy()
    c.that(np.array_equal(ti, np.arange(len(ti))), "meta/tasks.parquet: task_index is not 0, 1, …")
    c.that(len(ti) == info["total_tasks"], f"meta/tasks.parquet: {len(ti)} tasks, total_tasks {info['total_tasks']}")
    if episodes is not None:
        names = set(t.column("task").to_pylist())
        used = {x for row in episodes.column("tasks").to_pylist() for x in row}
        c.that(used <= names, f"meta/episodes: tasks {used - names} are not in meta/tasks.parquet")


def check_stats(c, root, info, tables):
    path = os.path.join(root, "meta/stats.json")
    if not c.that(os.path.isfile(path), f"{path}: missing"):
        return
    with open(path) as f:
        stats = json.load(f)
    frames = sum(t.num_rows for t in tables.values())
    for k, ft in info["features"].items():
        if ft["dtype"] in ("video", "string"):
            continue
        s = stats.get(k)
        if not c.that(s is not None and all(x in s for x in STATS), f"meta/stats.json: {k!r} lacks {STATS}"):
            continue
        want = (ft["shape"][2], 1, 1) if ft["dtype"] == "image" else tuple(ft["shape"])
        for x in ["min", "max", "mean", "std"]:
            c.that(np.shape(s[x]) == want, f"meta/stats.json: {k}.{x} has shape {np.shape(s[x])}, expected {want}")
        c.that(s["count"] == [frames], f"meta/stats.json: {k}.count {s['count']}, the data holds {frames} frames")
        if ft["dtype"] not in ("image",):
            parts = [t.column(k).combine_chunks() for t in tables.values()]
            flat = np.concatenate([
                (p.flatten() if pa.types.is_fixed_size_list(p.type) else p).to_numpy() for p in parts
            ]).astype(np.float64)
            if not c.that(flat.size == frames * int(np.prod(ft["shape"])),
                          f"data: column {k!r} holds {flat.size} values, not {ft['shape']} per frame"):
                continue
            flat = flat.reshape(-1, *ft["shape"])
            for x, f in [("min", np.min), ("max", np.max), ("mean", np.mean), ("std", np.std)]:
                c.that(np.allclose(np.ravel(s[x]), np.ravel(f(flat, axis=0)), rtol=1e-5, atol=1e-9),
                       f"meta/stats.json: {k}.{x} is not the data's")


def check_with_datasets(c, root, info):
    """Load the frames, episodes and tasks as LeRobot's loader does (lerobot/datasets:
    `get_hf_features_from_features`, `load_nested_dataset`, `load_tasks`), when Hugging
    Face `datasets` and pandas are installed; returns what was done."""
    try:
        import tempfile

        import datasets
        import pandas as pd
    except ImportError:
        return "LeRobot-style loading not run (pip install datasets pandas pillow to run it)"
    datasets.disable_progress_bars()
    feats = {}
    for k, ft in info["features"].items():
        shape = tuple(ft["shape"])
        if ft["dtype"] == "video":
            continue
        if ft["dtype"] == "image":
            feats[k] = datasets.Image()
        elif shape == (1,):
            feats[k] = datasets.Value(dtype=ft["dtype"])
        elif len(shape) == 1:
            feats[k] = datasets.Sequence(length=shape[0], feature=datasets.Value(dtype=ft["dtype"]))
        else:
            feats[k] = getattr(datasets, f"Array{len(shape)}D")(shape=shape, dtype=ft["dtype"])
    files = sorted(glob.glob(os.path.join(root, "data/*/*.parquet")))
    with tempfile.TemporaryDirectory() as cache:
        ds = datasets.Dataset.from_parquet(files, features=datasets.Features(feats), cache_dir=cache)
        c.that(len(ds) == info["total_frames"], f"datasets: {len(ds)} frames, total_frames {info['total_frames']}")
        last = ds[len(ds) - 1]
        for k, ft in info["features"].items():
            if ft["dtype"] == "image":
                img = last[k]
                h, w, ch = ft["shape"]
                c.that(img.size == (w, h) and len(img.getbands()) == ch,
                       f"datasets: {k} decodes as {img.mode} {img.size}, the feature says {ft['shape']}")
        ep_files = sorted(glob.glob(os.path.join(root, "meta/episodes/*/*.parquet")))
        eps = datasets.Dataset.from_parquet(ep_files, cache_dir=cache)
        eps = eps.select_columns([k for k in eps.features if not k.startswith("stats/")])
        c.that(len(eps) == info["total_episodes"], f"datasets: {len(eps)} episodes")
        end = eps[len(eps) - 1]["dataset_to_index"]
        c.that(end == len(ds), f"datasets: the last episode ends at {end}, the frames at {len(ds)}")
    tasks = pd.read_parquet(os.path.join(root, "meta/tasks.parquet"))
    tasks.index.name = "task"
    first = tasks.iloc[int(last["task_index"])].name
    c.that(isinstance(first, str) and int(tasks.loc[first].task_index) == int(last["task_index"]),
           f"pandas: task {last['task_index']} reads back as {first!r}, not its text")
    return (f"loaded as LeRobot does (datasets {datasets.__version__}, pandas {pd.__version__}): "
            f"{len(ds)} frames, the last one's task {first!r}")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    c = Check()
    info = check_info(c, root)
    if info is not None and not c.problems:
        tables = check_data(c, root, info)
        cols = check_index(c, info, tables)
        episodes = check_episodes(c, root, info, tables, cols)
        check_tasks(c, root, info, episodes)
        check_stats(c, root, info, tables)
        groups = sum(pq.ParquetFile(os.path.join(root, f)).num_row_groups for f in tables)
        c.that(groups == info["total_episodes"],
               f"data: {groups} row groups for {info['total_episodes']} episodes (LeRobot writes one per episode)")
        if not c.problems:
            loaded = check_with_datasets(c, root, info)
    for p in c.problems:
        print(f"problem: {p}")
    if c.problems:
        print(f"{root}: {len(c.problems)} problems, {c.passed} checks passed")
        return 1
    feats = ", ".join(f"{k} {ft['dtype']}{ft['shape']}" for k, ft in sorted(info["features"].items()))
    print(f"{root}: LeRobot {info['codebase_version']}, {info['total_episodes']} episodes, "
          f"{info['total_frames']} frames at {info['fps']} fps, {info['total_tasks']} tasks, "
          f"{len(tables)} data files (pyarrow {pa.__version__})")
    print(f"features: {feats}")
    print(loaded)
    print(f"every check passed ({c.passed} checks)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
