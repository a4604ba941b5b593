//! "Did you mean …?" for misspelt keys and names.

/// Optimal-string-alignment (restricted Damerau–Levenshtein) distance:
/// insertions, deletions, substitutions and adjacent transpositions.
pub(crate) fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let (n, m) = (a.len(), b.len());
    let mut d = vec![vec![0usize; m + 1]; n + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=n {
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[n][m]
}

/// The candidate `word` most likely stands for: within distance 2
/// (case-insensitive), or a candidate that is `word` plus a unit suffix
/// (`mass` → `mass_kg`), or `word` with a different unit suffix
/// (`mass_g` → `mass_kg`).
pub(crate) fn closest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let w = word.to_ascii_lowercase();
    let stem = |s: &str| {
        s.rsplit_once('_')
            .map_or(s.to_string(), |(head, _)| head.to_string())
    };
    let mut best: Option<(usize, &'a str)> = None;
    for &c in candidates {
        let d = distance(&w, c);
        let plausible = d <= 2
            || (w.len() >= 3 && c.starts_with(&format!("{w}_")))
            || (w.contains('_') && stem(&w) == stem(c));
        let better = match best {
            Some((bd, _)) => d < bd,
            None => true,
        };
        if plausible && better {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// "did you mean `x`? " (with its trailing space, to lead a message) or
/// nothing, when no candidate is close.
pub(crate) fn did_you_mean(word: &str, candidates: &[&str]) -> String {
    closest(word, candidates).map_or_else(String::new, |c| format!("did you mean `{c}`? "))
}

/// "did you mean `x`?" or "allowed: `a`, `b`, …".
pub(crate) fn hint(word: &str, candidates: &[&str]) -> String {
    match closest(word, candidates) {
        Some(c) => format!("did you mean `{c}`?"),
        None => format!("allowed: {}", list(candidates)),
    }
}

/// "`a`, `b`, `c`".
pub(crate) fn list(items: &[&str]) -> String {
    items
        .iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(distance("mass_kg", "mass_kg"), 0);
        assert_eq!(distance("mass_gk", "mass_kg"), 1); // transposition
        assert_eq!(distance("", "abc"), 3);
        assert_eq!(distance("kitten", "sitting"), 3);
    }

    #[test]
    fn suggestions() {
        let keys = ["mass_kg", "area_m2", "cl", "cd", "nose_radius_m"];
        assert_eq!(closest("mas_kg", &keys), Some("mass_kg"));
        assert_eq!(closest("mass", &keys), Some("mass_kg"));
        assert_eq!(closest("mass_g", &keys), Some("mass_kg"));
        assert_eq!(closest("Area_m2", &keys), Some("area_m2"));
        assert_eq!(closest("colour", &keys), None);
        assert!(hint("colour", &keys).starts_with("allowed: `mass_kg`"));
    }
}
