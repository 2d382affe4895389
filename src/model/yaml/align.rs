//! Lining up an old and a new list item by item: which items were kept, modified, deleted or
//! inserted (for patching a list in place and for comparing two models). Nothing here knows
//! the schema.

/// One step from the old list to the new one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Op {
    /// Old item `.0` became new item `.1`.
    Modify(usize, usize),
    /// Old item `.0` is gone.
    Delete(usize),
    /// Insert new item `.0` at `.1`.
    Insert(usize, PlaceKey),
}

/// Where an inserted item goes, relative to the old items.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PlaceKey {
    /// After old item `.0`.
    After(usize),
    /// Before old item `.0`.
    Before(usize),
    /// The old list was empty.
    Empty,
}

/// Most edit operations the list alignment searches for before it pairs the items up by
/// position instead (still correct, only less minimal).
const MAX_ALIGN_EDITS: usize = 64;

/// Line up an old and a new list: kept items, modified ones, deletions and insertions, in
/// order. Equal runs at both ends are kept; the middle is aligned by the longest common
/// subsequence (Myers, bounded), and each stretch between kept items pairs its old and new
/// items up as modifications, the rest being deletions or insertions.
pub(crate) fn align<T: PartialEq>(old: &[T], new: &[T]) -> Vec<Op> {
    let mut pre = 0;
    while pre < old.len() && pre < new.len() && old[pre] == new[pre] {
        pre += 1;
    }
    let mut suf = 0;
    while suf < old.len() - pre
        && suf < new.len() - pre
        && old[old.len() - 1 - suf] == new[new.len() - 1 - suf]
    {
        suf += 1;
    }
    let a = &old[pre..old.len() - suf];
    let b = &new[pre..new.len() - suf];
    // Too many differences (every value scaled, say): pair up by position.
    let matches: Vec<(usize, usize)> = lcs(a, b, MAX_ALIGN_EDITS).unwrap_or_default();
    let mut ops = Vec::new();
    let (mut o, mut n) = (0, 0);
    let stretch = |o0: usize, o1: usize, n0: usize, n1: usize, ops: &mut Vec<Op>| {
        let paired = (o1 - o0).min(n1 - n0);
        for k in 0..paired {
            if a[o0 + k] != b[n0 + k] {
                ops.push(Op::Modify(pre + o0 + k, pre + n0 + k));
            }
        }
        for k in paired..(o1 - o0) {
            ops.push(Op::Delete(pre + o0 + k));
        }
        let place = if paired > 0 {
            PlaceKey::After(pre + o0 + paired - 1)
        } else if pre + o0 > 0 {
            PlaceKey::After(pre + o0 - 1)
        } else if !old.is_empty() {
            PlaceKey::Before(0)
        } else {
            PlaceKey::Empty
        };
        for k in paired..(n1 - n0) {
            ops.push(Op::Insert(pre + n0 + k, place));
        }
    };
    for &(mo, mn) in &matches {
        stretch(o, mo, n, mn, &mut ops);
        o = mo + 1;
        n = mn + 1;
    }
    stretch(o, a.len(), n, b.len(), &mut ops);
    ops
}

/// The matched index pairs of a longest common subsequence of `a` and `b`, by Myers' O(ND)
/// algorithm; `None` when more than `max_d` insertions and deletions are needed.
fn lcs<T: PartialEq>(a: &[T], b: &[T], max_d: usize) -> Option<Vec<(usize, usize)>> {
    let n = a.len() as isize;
    let m = b.len() as isize;
    let max_d = max_d.min((n + m) as usize) as isize;
    let off = max_d + 1;
    let size = (2 * max_d + 3) as usize;
    let mut v = vec![0isize; size];
    let mut trace: Vec<Vec<isize>> = Vec::new();
    let idx = |k: isize| (k + off) as usize;
    for d in 0..=max_d {
        trace.push(v.clone());
        let mut k = -d;
        while k <= d {
            let mut x = if k == -d || (k != d && v[idx(k - 1)] < v[idx(k + 1)]) {
                v[idx(k + 1)]
            } else {
                v[idx(k - 1)] + 1
            };
            let mut y = x - k;
            while x < n && y < m && a[x as usize] == b[y as usize] {
                x += 1;
                y += 1;
            }
            v[idx(k)] = x;
            if x >= n && y >= m {
                // Walk back through the trace.
                let mut pairs = Vec::new();
                let (mut x, mut y) = (n, m);
                for d in (0..=d).rev() {
                    let v = &trace[d as usize];
                    let k = x - y;
                    let prev_k = if k == -d || (k != d && v[idx(k - 1)] < v[idx(k + 1)]) {
                        k + 1
                    } else {
                        k - 1
                    };
                    let prev_x = v[idx(prev_k)];
                    let prev_y = prev_x - prev_k;
                    while x > prev_x && y > prev_y {
                        x -= 1;
                        y -= 1;
                        pairs.push((x as usize, y as usize));
                    }
                    if d > 0 {
                        x = prev_x;
                        y = prev_y;
                    }
                }
                pairs.reverse();
                return Some(pairs);
            }
            k += 2;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lcs_finds_the_kept_items() {
        let a = [1, 2, 3, 4, 5];
        let b = [1, 3, 4, 9, 5];
        assert_eq!(
            lcs(&a, &b, 10).unwrap(),
            vec![(0, 0), (2, 1), (3, 2), (4, 4)]
        );
        assert!(lcs(&[1, 2, 3], &[4, 5, 6], 2).is_none());
        assert_eq!(lcs::<i32>(&[], &[], 4).unwrap(), vec![]);
        assert_eq!(lcs(&[1], &[], 4).unwrap(), vec![]);
    }

    #[test]
    fn alignment() {
        // one modified
        assert_eq!(align(&[1, 2, 3], &[1, 7, 3]), vec![Op::Modify(1, 1)]);
        // one inserted after the first
        assert_eq!(
            align(&[1, 2, 3], &[1, 5, 2, 3]),
            vec![Op::Insert(1, PlaceKey::After(0))]
        );
        // at the front, at the back
        assert_eq!(
            align(&[1, 2], &[0, 1, 2]),
            vec![Op::Insert(0, PlaceKey::Before(0))]
        );
        assert_eq!(
            align(&[1, 2], &[1, 2, 3]),
            vec![Op::Insert(2, PlaceKey::After(1))]
        );
        // deleted
        assert_eq!(align(&[1, 2, 3], &[1, 3]), vec![Op::Delete(1)]);
        // modified and inserted next to it
        assert_eq!(
            align(&[1, 2, 3], &[1, 8, 9, 3]),
            vec![Op::Modify(1, 1), Op::Insert(2, PlaceKey::After(1))]
        );
        // far apart
        let old: Vec<i32> = (0..1000).collect();
        let mut new = old.clone();
        new.remove(900);
        new.insert(10, -1);
        new[500] = -5;
        let ops = align(&old, &new);
        assert_eq!(
            ops,
            vec![
                Op::Insert(10, PlaceKey::After(9)),
                Op::Modify(499, 500),
                Op::Delete(900)
            ]
        );
        // everything changed and one more: paired by position
        let old: Vec<i32> = (0..500).collect();
        let new: Vec<i32> = (1000..1501).collect();
        let ops = align(&old, &new);
        assert_eq!(ops.len(), 501);
        assert_eq!(ops[500], Op::Insert(500, PlaceKey::After(499)));
    }

    use proptest::prelude::*;

    proptest! {
        /// Any two lists: the operations account for every item once, the items they leave
        /// alone are equal and in order on both sides, and a modification pairs two items
        /// that differ.
        #[test]
        fn the_operations_account_for_every_item(
            old in prop::collection::vec(0..4u8, 0..40),
            new in prop::collection::vec(0..4u8, 0..40),
        ) {
            let ops = align(&old, &new);
            let mut old_used = vec![false; old.len()];
            let mut new_used = vec![false; new.len()];
            let mut pairs = Vec::new();
            for op in &ops {
                match *op {
                    Op::Modify(o, n) => {
                        prop_assert!(!old_used[o] && !new_used[n]);
                        prop_assert_ne!(old[o], new[n]);
                        old_used[o] = true;
                        new_used[n] = true;
                        pairs.push((o, n));
                    }
                    Op::Delete(o) => {
                        prop_assert!(!old_used[o]);
                        old_used[o] = true;
                    }
                    Op::Insert(n, place) => {
                        prop_assert!(!new_used[n]);
                        new_used[n] = true;
                        match place {
                            PlaceKey::After(o) => prop_assert!(o < old.len()),
                            PlaceKey::Before(o) => prop_assert_eq!(o, 0),
                            PlaceKey::Empty => prop_assert!(old.is_empty()),
                        }
                    }
                }
            }
            let kept_old: Vec<usize> = (0..old.len()).filter(|&i| !old_used[i]).collect();
            let kept_new: Vec<usize> = (0..new.len()).filter(|&i| !new_used[i]).collect();
            prop_assert_eq!(kept_old.len(), kept_new.len());
            for (&o, &n) in kept_old.iter().zip(&kept_new) {
                prop_assert_eq!(old[o], new[n]);
                pairs.push((o, n));
            }
            // Kept and modified items keep their order on both sides.
            pairs.sort_unstable();
            prop_assert!(pairs.windows(2).all(|w| w[0].1 < w[1].1), "{:?}", pairs);
        }
    }
}
