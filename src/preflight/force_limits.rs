//! Whether the force limits are set: the body region's limit that caps everything, the
//! operator's ceiling for this patient, what the envelope holds between skills, and no
//! node asking for more than the cap.

use bt_core::{NodeInfo, NodeKind};
use hal::safety::{BASE_FORCE_LIMIT, BodyRegion, PINCH_LIMIT};

use super::checklist::{Item, Line};

/// Where the operator's ceiling comes from, and its value, N.
#[derive(Clone, Debug, PartialEq)]
pub struct Ceiling {
    /// The ceiling, N.
    pub newtons: f64,
    /// Where it was set, in words ("the catalog's force_ceiling_n").
    pub source: String,
}

/// The item for `region`, the operator's `ceiling` if one is set, the F/T deadline (ms)
/// and the nodes of the tree, if one is checked.
pub fn force_limits(
    region: BodyRegion,
    ceiling: Option<&Ceiling>,
    deadline_ms: f64,
    nodes: Option<&[NodeInfo]>,
) -> Item {
    let region_max = region.max_force();
    let mut lines = vec![Line::pass(format!(
        "body region {region:?}: contact force at most {region_max:.0} N (ISO/TS 15066)"
    ))];
    let cap = match ceiling {
        Some(c) => {
            let ok = c.newtons.is_finite() && c.newtons > 0.0;
            let cap = c.newtons.min(region_max);
            lines.push(Line::check(
                ok,
                format!(
                    "operator ceiling {:.0} N ({}): skills' limits capped at {cap:.0} N",
                    c.newtons, c.source
                ),
            ));
            cap
        }
        None => {
            lines.push(Line::pass(format!(
                "no operator ceiling set: skills' limits capped at the region's {region_max:.0} N"
            )));
            region_max
        }
    };
    lines.push(Line::pass(format!(
        "limit between skills {BASE_FORCE_LIMIT:.0} N, pinch at most {PINCH_LIMIT:.0} N, F/T data at most {deadline_ms:.0} ms old"
    )));
    for node in nodes.unwrap_or_default() {
        if !matches!(node.kind, NodeKind::Action | NodeKind::Condition) {
            continue;
        }
        let asked = node
            .params
            .iter()
            .find(|(p, _)| p == "force_limit")
            .and_then(|(_, v)| v.parse::<f64>().ok());
        if let Some(n) = asked.filter(|n| *n > cap) {
            lines.push(Line::fail(format!(
                "{} at {} ({}) asks for a {n:.0} N limit, above the {cap:.0} N cap",
                node.type_name, node.path, node.location
            )));
        }
    }
    Item::new("force limits are set", lines)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bt_core::syntax::MemoryProvider;

    #[test]
    fn the_cap_is_the_lower_of_ceiling_and_region_and_a_node_above_it_fails() {
        let text = r#"TreeFile(main: "t", trees: { "t": Tree(root: Sequence([
            Action("MoveTo", { "position": [0.0, 0.0, 0.3], "force_limit": 15.0 }),
            Action("MoveTo", { "position": [0.0, 0.0, 0.3], "force_limit": 25.0 }),
        ])) })"#;
        let files = MemoryProvider::new().add("t.ron", text);
        let tree = bt_core::load(&crate::registry(), &files, "t.ron".as_ref(), None).unwrap();
        let nodes = tree.tree.nodes();
        let fragile = Ceiling {
            newtons: 20.0,
            source: "fragile skin".into(),
        };
        let item = force_limits(BodyRegion::LowerLeg, Some(&fragile), 5.0, Some(nodes));
        assert!(!item.passed);
        let texts: Vec<&str> = item.lines.iter().map(|l| l.text.as_str()).collect();
        assert_eq!(
            texts[..3],
            [
                "body region LowerLeg: contact force at most 130 N (ISO/TS 15066)",
                "operator ceiling 20 N (fragile skin): skills' limits capped at 20 N",
                "limit between skills 10 N, pinch at most 6 N, F/T data at most 5 ms old",
            ]
        );
        assert_eq!(item.lines.len(), 4, "only the 25 N request: {texts:?}");
        assert!(
            texts[3].starts_with("MoveTo at t/Sequence/MoveTo")
                && texts[3].ends_with("asks for a 25 N limit, above the 20 N cap"),
            "{}",
            texts[3]
        );
        let item = force_limits(BodyRegion::LowerLeg, None, 5.0, Some(nodes));
        assert!(item.passed, "130 N caps both");
    }
}
