//! The console's new pages: the leg's preview (both strips planned and their reach
//! checked, then drawn) and the designer view's replay (a leg run's recording read, then
//! the tree and board at a time drawn).

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use redress::catalog::Catalog;
use redress::console::designer::replay::Replay;
use redress::console::pages::designer;
use redress::console::preview::{preview, svg};
use redress::run::{Recording, Run, Settings, World, procedure_tree};

fn pages(c: &mut Criterion) {
    let catalog = Catalog::open(None).expect("the catalog");
    let leg = catalog.find("leg").expect("the leg").clone();
    c.bench_function("console_preview_leg_plan_and_reach", |b| {
        b.iter(|| std::hint::black_box(preview(&leg).map(|p| p.strips.len())))
    });
    let plan = preview(&leg).expect("a preview");
    c.bench_function("console_preview_leg_draw", |b| {
        b.iter(|| std::hint::black_box(svg::draw(&plan, 25.0).len()))
    });

    let dir = tempfile::tempdir().expect("a folder");
    let path = dir.path().join("leg.mcap");
    let mut loaded = procedure_tree(&leg).expect("the tree");
    let mut world = World::simulated(leg.world(None).expect("a world"), Some(&leg.scenario))
        .expect("the simulator");
    Run::new(Settings {
        max_time: Duration::from_secs(900),
        ..Settings::default()
    })
    .procedure(&leg.id)
    .record(Recording {
        path: path.clone(),
        command: "bench".into(),
        files: loaded.files.clone(),
    })
    .execute(&mut loaded.tree, &mut world)
    .expect("the leg runs");
    c.bench_function("console_designer_read_leg_recording", |b| {
        b.iter(|| std::hint::black_box(Replay::open(&path).map(|r| r.nodes.len())))
    });
    let replay = Replay::open(&path).expect("a replay");
    let t = replay.duration_s() * 0.9;
    c.bench_function("console_designer_replay_at_and_draw", |b| {
        b.iter(|| {
            let m = replay.at(t);
            std::hint::black_box(designer::replay(1, &replay, t, &m).len())
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = pages
}
criterion_main!(benches);
