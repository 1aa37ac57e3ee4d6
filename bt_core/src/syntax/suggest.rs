//! "Did you mean" suggestions for misspelled names.

/// The closest candidate to `word`, phrased as a help line, if one is close enough.
pub fn did_you_mean<'a>(word: &str, candidates: impl Iterator<Item = &'a str>) -> Option<String> {
    closest(word, candidates).map(|c| format!("did you mean `{c}`?"))
}

/// The candidate closest to `word` (case-insensitive Jaro-Winkler ≥ 0.8), if any; ties go
/// to the alphabetically first name, so the same input always gets the same suggestion
/// whatever order the candidates come in.
pub fn closest<'a>(word: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let lower = word.to_lowercase();
    candidates
        .map(|c| (strsim::jaro_winkler(&lower, &c.to_lowercase()), c))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0).then_with(|| b.1.cmp(a.1)))
        .map(|(_, c)| c)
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
    }
}
