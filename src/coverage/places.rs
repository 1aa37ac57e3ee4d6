//! The places of a tree file that most want a test: branches no run reached, and
//! recovery branches no run took to their end, ranked by how many nodes they leave
//! untested. A place written once and expanded several times (a subtree used twice) is
//! one place: its instances add up.

use super::report::{NodeCoverage, Place};

/// Every place that wants a test, most untested nodes first.
pub fn least_covered(nodes: &[NodeCoverage]) -> Vec<Place> {
    let size = subtree_sizes(nodes);
    let mut found: Vec<(usize, String, usize)> = Vec::new();
    for n in nodes {
        let parent_reached = n.parent.is_none_or(|p| nodes[p].counts.reached());
        if !n.counts.reached() && parent_reached {
            let why = match n
                .parent
                .and_then(|p| nodes[p].recovery.as_ref().map(|r| (p, r)))
            {
                Some((p, r)) if r.branches.iter().any(|b| b.node == n.id) => {
                    format!("never ticked: the recovery of {}", label(&nodes[p]))
                }
                _ => "never ticked".to_string(),
            };
            found.push((n.id, why, size[n.id]));
        }
        if !n.counts.reached() {
            continue;
        }
        for b in n.recovery.iter().flat_map(|r| &r.branches) {
            // A branch no run reached is listed as never ticked, where it is written.
            if b.covered() || !nodes[b.node].counts.reached() {
                continue;
            }
            let why = if b.started == 0 {
                format!("recovery never ran: {}", b.what)
            } else {
                format!("recovery never ran to its end: {}", b.what)
            };
            found.push((n.id, why, size[b.node]));
        }
    }
    let mut places: Vec<Place> = Vec::new();
    for (id, why, untested) in found {
        let n = &nodes[id];
        match places
            .iter_mut()
            .find(|p| p.location == n.location && p.why == why)
        {
            Some(p) => {
                p.untested += untested;
                p.instances.push(n.path.clone());
            }
            None => places.push(Place {
                location: n.location.clone(),
                node: label(n),
                why,
                untested,
                instances: vec![n.path.clone()],
            }),
        }
    }
    places.sort_by(|a, b| {
        b.untested
            .cmp(&a.untested)
            .then_with(|| a.location.cmp(&b.location))
    });
    places
}

fn label(n: &NodeCoverage) -> String {
    super::recovery::label(n.name.as_deref(), &n.type_name)
}

/// Nodes in each node's subtree, itself included.
fn subtree_sizes(nodes: &[NodeCoverage]) -> Vec<usize> {
    let mut size = vec![1; nodes.len()];
    // Children have larger ids than their parents (the tree is numbered depth first),
    // but a table that says otherwise must not loop: sizes are summed leaves up.
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(depth(nodes, i)));
    for i in order {
        if let Some(p) = nodes[i].parent {
            size[p] += size[i];
        }
    }
    size
}

fn depth(nodes: &[NodeCoverage], mut i: usize) -> usize {
    let mut d = 0;
    while let Some(p) = nodes[i].parent {
        d += 1;
        i = p;
        if d > nodes.len() {
            break;
        }
    }
    d
}
