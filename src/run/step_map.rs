//! Which step a node's transitions belong to. A step is a named node with no named
//! ancestor; one inside a `Repeat` is a step per repetition (`strip` runs as `strip_1`,
//! `strip_2`, …), as many as its Repeats plan from the blackboard when the map is made.

use bt_core::{NodeId, NodeInfo, NodeStatus, Transition, Tree};

/// The steps of a tree and the step each transition is part of.
#[derive(Clone, Debug, Default)]
pub struct StepMap {
    /// Step names and their nodes, in tree order (repetitions in order).
    steps: Vec<(String, NodeId)>,
    /// Per node: its first step and how many steps it is (0: not a step).
    of: Vec<(usize, u32)>,
    /// Per node: how often it has started, so which repetition is running.
    starts: Vec<u32>,
}

impl StepMap {
    /// The steps of `tree` with its blackboard as it holds now (a procedure's parameters
    /// written in, so `Repeat("{count}", ..)` plans the catalog's count).
    pub fn of<W: ?Sized>(tree: &Tree<W>) -> StepMap {
        StepMap::from_nodes(tree.nodes(), |id| tree.planned_repetitions(id))
    }

    /// The steps among `nodes`, each Repeat running its child `planned(repeat)` times
    /// (`None`: once).
    pub fn from_nodes(nodes: &[NodeInfo], planned: impl Fn(NodeId) -> Option<u32>) -> StepMap {
        let mut map = StepMap {
            of: vec![(0, 0); nodes.len()],
            starts: vec![0; nodes.len()],
            ..StepMap::default()
        };
        for (i, n) in nodes.iter().enumerate() {
            let Some(name) = &n.name else { continue };
            let mut repeated = false;
            let mut copies = 1u32;
            let mut p = n.parent;
            let mut named_above = false;
            while let Some(id) = p {
                let above = &nodes[id.index()];
                named_above |= above.name.is_some();
                if above.type_name == "Repeat" {
                    repeated = true;
                    copies = copies.saturating_mul(planned(id).unwrap_or(1));
                }
                p = above.parent;
            }
            if named_above {
                continue;
            }
            map.of[i] = (map.steps.len(), copies);
            let node = NodeId(i as u32);
            if repeated {
                map.steps
                    .extend((1..=copies).map(|k| (format!("{name}_{k}"), node)));
            } else {
                map.steps.push((name.clone(), node));
            }
        }
        map
    }

    /// Step names and their nodes, in order.
    pub fn steps(&self) -> &[(String, NodeId)] {
        &self.steps
    }

    /// The step `t` is part of, if any. A start from idle moves a repeated step on to its
    /// next repetition; starts beyond the plan count as its last.
    pub fn step(&mut self, t: &Transition<'_>) -> Option<usize> {
        let i = t.node.index();
        let (first, copies) = *self.of.get(i)?;
        if copies == 0 {
            return None;
        }
        if t.to == NodeStatus::Running && t.from == NodeStatus::Idle {
            self.starts[i] += 1;
        }
        let copy = self.starts[i].saturating_sub(1).min(copies - 1);
        Some(first + copy as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry;

    #[test]
    fn a_step_in_a_repeat_is_one_step_per_planned_repetition_in_order() {
        let text = r#"TreeFile(main: "m", trees: { "m": Tree(blackboard: {"n": 3}, root: Sequence([
            Named("first", Action("AlwaysSuccess")),
            Repeat("{n}", Named("strip", Sequence([Named("inner", Action("AlwaysSuccess"))]))),
            Named("last", Action("AlwaysSuccess")),
        ])) })"#;
        let mut tree = bt_core::load_str(&registry(), "t.ron", text).unwrap().tree;
        let names = |m: &StepMap| m.steps().iter().map(|s| s.0.clone()).collect::<Vec<_>>();
        assert_eq!(
            names(&StepMap::of(&tree)),
            ["first", "strip_1", "strip_2", "strip_3", "last"]
        );
        tree.blackboard_mut().set("n", 0i64).unwrap();
        assert_eq!(
            names(&StepMap::of(&tree)),
            ["first", "last"],
            "none planned"
        );
        tree.blackboard_mut().set("n", 2i64).unwrap();
        let mut map = StepMap::of(&tree);
        let strip = tree
            .nodes()
            .iter()
            .position(|n| n.name.as_deref() == Some("strip"))
            .unwrap();
        let t = |from, to| Transition {
            time: std::time::Duration::ZERO,
            node: NodeId(strip as u32),
            path: "",
            node_type: "Sequence",
            from,
            to,
        };
        use NodeStatus::*;
        let seen: Vec<_> = [
            t(Idle, Running),
            t(Running, Success),
            t(Success, Idle),
            t(Idle, Running),
            t(Running, Failure),
            t(Failure, Idle),
            t(Idle, Running),
        ]
        .iter()
        .map(|t| map.step(t))
        .collect();
        assert_eq!(
            seen,
            [1, 1, 1, 2, 2, 2, 2].map(Some),
            "starts move it on; a start beyond the plan stays on the last"
        );
    }
}
