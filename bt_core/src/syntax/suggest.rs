//! "Did you mean" suggestions for misspelled names.

use std::cell::Cell;

/// The closest candidate to `word`, phrased as a help line, if one is close enough.
pub fn did_you_mean<'a>(word: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
    closest(word, candidates).map(|c| format!("did you mean `{c}`?"))
}

/// Longest name compared, bytes: a comparison costs the product of the lengths, and names
/// this long are not typos of one another.
pub const MAX_NAME_LEN: usize = 128;

/// Name comparisons one load may spend on suggestions: a hostile file with a hundred
/// thousand misspelt references to a hundred thousand trees must not take hours for its
/// "did you mean"s (which past [`super::MAX_FINDINGS`] are not even shown).
pub const COMPARISONS_PER_LOAD: usize = 2_000_000;

/// The candidate closest to `word` (case-insensitive Jaro-Winkler ≥ 0.8), if any; ties go
/// to the alphabetically first name, so the same input always gets the same suggestion
/// whatever order the candidates come in. Names longer than [`MAX_NAME_LEN`] get none.
pub fn closest<'a>(word: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    closest_within(word, candidates, &Cell::new(usize::MAX))
}

/// [`closest`], spending one of `budget` per candidate compared; none once it is spent.
pub fn closest_within<'a>(
    word: &str,
    candidates: impl Iterator<Item = &'a str>,
    budget: &Cell<usize>,
) -> Option<&'a str> {
    if word.len() > MAX_NAME_LEN {
        return None;
    }
    let lower = word.to_lowercase();
    candidates
        .filter(|c| c.len() <= MAX_NAME_LEN)
        .take_while(|_| {
            let left = budget.get();
            budget.set(left.saturating_sub(1));
            left > 0
        })
        .map(|c| (strsim::jaro_winkler(&lower, &c.to_lowercase()), c))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0).then_with(|| b.1.cmp(a.1)))
        .map(|(_, c)| c)
}

/// [`did_you_mean`] within a budget of comparisons.
pub fn did_you_mean_within<'a>(
    word: &str,
    candidates: impl Iterator<Item = &'a str>,
    budget: &Cell<usize>,
) -> Option<String> {
    closest_within(word, candidates, budget).map(|c| format!("did you mean `{c}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        let names = ["Sequence", "Fallback", "ReactiveSequence"];
        assert_eq!(
            did_you_mean("Sequnce", names.into_iter()).as_deref(),
            Some("did you mean `Sequence`?")
        );
        assert_eq!(
            did_you_mean("fallback", names.into_iter()).as_deref(),
            Some("did you mean `Fallback`?")
        );
        assert_eq!(did_you_mean("Banana", names.into_iter()), None);
        let tied = ["tree3", "tree1", "tree2"];
        assert_eq!(
            closest("treeX", tied.into_iter()),
            Some("tree1"),
            "ties break by name"
        );
        let long = "a".repeat(MAX_NAME_LEN + 1);
        let longer = "a".repeat(MAX_NAME_LEN + 2);
        assert_eq!(closest(&long, [longer.as_str()].into_iter()), None);
        let budget = Cell::new(2);
        assert_eq!(
            closest_within("tree3", tied.into_iter(), &budget),
            Some("tree3")
        );
        assert_eq!(budget.get(), 0);
        assert_eq!(
            closest_within("tree3", tied.into_iter(), &budget),
            None,
            "spent"
        );
    }
}
