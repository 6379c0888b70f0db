//! "Did you mean …?" for unknown keys: the valid key nearest to the one written, by edit
//! distance (docs/design.md §6).

/// Levenshtein edit distance between `a` and `b` (insertions, deletions, substitutions of
/// characters), O(|a|·|b|) time, O(|b|) memory.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = (diag + usize::from(ca != cb)).min(up + 1).min(row[j] + 1);
            diag = up;
        }
    }
    row[b.len()]
}

/// The candidate nearest to `word` when it is close enough to be a likely typo (distance at
/// most a third of the longer name, and at least 1 edit allowed); ties go to the first.
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|&(d, c)| d <= limit.max(c.chars().count() / 3))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// For serde's `unknown field `x`, expected one of `a`, `b`` (or `expected `a``) message, the
/// nearest expected name; `None` for any other message or when nothing is close.
pub fn suggestion_for_unknown_field(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown field `")?;
    let (word, rest) = rest.split_once('`')?;
    let expected: Vec<&str> = rest
        .split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s)
        .collect();
    nearest(word, expected).map(str::to_string)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_match_hand_counts() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("latency_frame", "latency_frames"), 1);
        assert_eq!(edit_distance("flaw", "lawn"), 2);
    }

    #[test]
    fn suggests_the_nearest_expected_field() {
        let m =
            "unknown field `latency_frame`, expected one of `pixel_um`, `latency_frames`, `fps`";
        assert_eq!(
            suggestion_for_unknown_field(m).as_deref(),
            Some("latency_frames")
        );
        let far = "unknown field `zzzzzzzz`, expected one of `pixel_um`, `fps`";
        assert_eq!(suggestion_for_unknown_field(far), None);
        assert_eq!(suggestion_for_unknown_field("invalid type: string"), None);
    }
}
