//! The optimal one-to-one assignment (the Kuhn–Munkres algorithm with potentials), shared by
//! mode tracking across edits (`tracking`, on MAC scores) and by the flutter branches across
//! speeds and reduced frequencies (`flutter::track`, on costs).

use nalgebra::DMatrix;

/// The one-to-one assignment of rows to columns that maximizes the sum of `score` (the
/// Kuhn–Munkres algorithm with potentials, O(n² m)); every row of the smaller side is
/// assigned. Returns `(row, column)` pairs.
pub fn maximize(score: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let (r, c) = score.shape();
    if r == 0 || c == 0 {
        return Vec::new();
    }
    // The algorithm assigns every row of an n × m cost matrix with n ≤ m.
    let transposed = r > c;
    let (n, m) = if transposed { (c, r) } else { (r, c) };
    let cost = |i: usize, j: usize| -> f64 {
        let s = if transposed {
            score[(j, i)]
        } else {
            score[(i, j)]
        };
        if s.is_finite() { -s } else { 0.0 }
    };
    // 1-based potentials u (rows), v (columns); p[j] the row assigned to column j (0: none).
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; m + 1];
    let mut p = vec![0usize; m + 1];
    let mut way = vec![0usize; m + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![f64::INFINITY; m + 1];
        let mut used = vec![false; m + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = f64::INFINITY;
            let mut j1 = 0;
            for j in 1..=m {
                if !used[j] {
                    let cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=m {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out: Vec<(usize, usize)> = (1..=m)
        .filter(|&j| p[j] != 0)
        .map(|j| {
            let (row, col) = (p[j] - 1, j - 1);
            if transposed { (col, row) } else { (row, col) }
        })
        .collect();
    out.sort_unstable();
    out
}

/// The minimum-cost assignment of every row to a distinct column (rows ≤ columns): the column
/// of each row. `cost[r][c]`, rows of equal length.
pub fn minimize(cost: &[Vec<f64>]) -> Vec<usize> {
    let n = cost.len();
    let m = cost.first().map_or(0, Vec::len);
    let score = DMatrix::from_fn(n, m, |i, j| -cost[i][j]);
    let mut out = vec![0usize; n];
    for (r, c) in maximize(&score) {
        out[r] = c;
    }
    out
}
