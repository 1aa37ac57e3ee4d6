//! Ports renamed with their unit (`length` in m → `length_mm`): a tree still written with
//! the former name fails to load at that name, told the new one and how to convert.

use std::path::Path;
use std::sync::Arc;

use crate::common::{World, registry};
use bt_core::syntax::MemoryProvider;
use bt_core::{Ctx, Leaf, NodeManifest, NodeResult, Registry, Report, Status, validate};

bt_core::leaf_ports! {
    /// Stretch's ports: two renamed, one not.
    struct Stretch {
        /// How far to stretch.
        length_mm: in f64, required, unit("mm"), range(1.0..=1000.0),
            renamed_from("length", "m", 1000.0);
        /// The tool's orientation.
        rpy_deg: in Arc<[f64]> = [180.0, 0.0, 0.0], unit("°"),
            renamed_from("rpy", "rad", 180.0 / std::f64::consts::PI);
        /// How far it went.
        reached_mm: out f64, unit("mm"), renamed_from("reached", "m", 1000.0);
        /// Pull.
        force: in f64 = 1.0, unit("N");
    }
}

impl Leaf<World> for Stretch {
    fn on_start(&mut self, cx: &mut Ctx<'_, World>) -> NodeResult {
        let l = self.length_mm(cx)?;
        cx.set(&self.reached_mm, l)?;
        Ok(Status::Success)
    }
}

fn stretch_registry() -> Registry<World> {
    let mut r = registry();
    r.register(
        NodeManifest::action("Stretch", "Stretches.").ports(Stretch::specs()),
        Stretch::bind,
    )
    .unwrap();
    r
}

fn check(root: &str) -> Report {
    let text = format!("TreeFile(main: \"t\", trees: {{ \"t\": Tree(root: {root}) }})");
    validate(
        &stretch_registry(),
        &MemoryProvider::new().add("t.ron", text),
        Path::new("t.ron"),
    )
}

/// (code, line, column, help) of every finding.
fn found(r: &Report) -> Vec<(&'static str, usize, usize, String)> {
    r.diagnostics
        .iter()
        .map(|d| {
            let (l, c) = d.line_col(&r.sources);
            (d.code, l, c, d.help.clone().unwrap_or_default())
        })
        .collect()
}

#[test]
fn the_declaration_keeps_the_former_name_and_unit() {
    let specs = Stretch::specs();
    let was = specs[0].renamed.expect("length_mm was renamed");
    assert_eq!((was.name, was.unit, was.factor), ("length", "m", 1000.0));
    assert_eq!(specs[2].renamed.map(|r| r.name), Some("reached"));
    assert!(specs[3].renamed.is_none(), "force was never renamed");
}

#[test]
fn a_former_name_fails_at_itself_with_the_new_name_and_the_files_value_converted() {
    let r = check(r#"Action("Stretch", { "length": 0.12 })"#);
    assert_eq!(
        found(&r),
        [(
            "unknown-port",
            1,
            66,
            "`length` is now `length_mm` (millimetres: 0.12 m is 120 mm)".to_string()
        )],
        "reported once, not also as the missing length_mm:\n{}",
        r.render()
    );
    let text = r.render();
    assert!(
        text.contains("`Stretch` has no port `length`: it was renamed `length_mm`"),
        "{text}"
    );
}

#[test]
fn lists_inputs_and_outputs_bound_to_keys_are_converted_too() {
    let r = check(
        r#"Action("Stretch", { "length_mm": 50, "rpy": [3.141592653589793, 0.0, 1.5707963267948966], "reached": "{r}" })"#,
    );
    let helps: Vec<String> = found(&r).into_iter().map(|f| f.3).collect();
    assert_eq!(
        helps,
        [
            "`rpy` is now `rpy_deg` (degrees: [3.141593, 0, 1.570796] rad is [180, 0, 90] °)",
            "`reached` is now `reached_mm` (millimetres: 1 m is 1000 mm)",
        ],
        "{}",
        r.render()
    );
}

#[test]
fn the_new_names_load_and_an_unrelated_typo_still_gets_a_did_you_mean() {
    let ok = check(r#"Action("Stretch", { "length_mm": 120.0, "reached_mm": "{r}" })"#);
    assert!(ok.diagnostics.is_empty(), "{}", ok.render());
    let typo = check(r#"Action("Stretch", { "length_mm": 120.0, "forse": 2.0 })"#);
    assert_eq!(
        found(&typo)
            .into_iter()
            .map(|f| (f.0, f.3))
            .collect::<Vec<_>>(),
        [("unknown-port", "did you mean `force`?".to_string())]
    );
}
