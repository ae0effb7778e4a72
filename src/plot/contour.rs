//! Level lines of a field sampled on a rectangular grid: marching squares with linear
//! interpolation along the cell edges, the segments joined into polylines.

/// The lines where `z = level` for `z[i · xs.len() + j]` sampled at `(xs[j], ys[i])`
/// (both ascending). A sample equal to `level` counts as above it. Ambiguous cells (the
/// saddles, two opposite corners above) are resolved by the mean of the four corners.
/// Each polyline is a list of points; a closed line ends where it starts.
pub fn contour(xs: &[f64], ys: &[f64], z: &[f64], level: f64) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 || z.len() != nx * ny {
        return Vec::new();
    }
    let at = |i: usize, j: usize| z[i * nx + j];
    let above = |i: usize, j: usize| at(i, j) >= level;
    // Edge ids: horizontal edge (i, j)–(i, j+1) is `2 (i nx + j)`, vertical edge
    // (i, j)–(i+1, j) is `2 (i nx + j) + 1`.
    let h = |i: usize, j: usize| 2 * (i * nx + j);
    let v = |i: usize, j: usize| 2 * (i * nx + j) + 1;
    let point = |e: usize| -> (f64, f64) {
        let k = e / 2;
        let (i, j) = (k / nx, k % nx);
        let (i2, j2) = if e.is_multiple_of(2) {
            (i, j + 1)
        } else {
            (i + 1, j)
        };
        let (z0, z1) = (at(i, j), at(i2, j2));
        let t = if z1 == z0 {
            0.5
        } else {
            (level - z0) / (z1 - z0)
        };
        (xs[j] + t * (xs[j2] - xs[j]), ys[i] + t * (ys[i2] - ys[i]))
    };
    let mut segments: Vec<(usize, usize)> = Vec::new();
    for i in 0..ny - 1 {
        for j in 0..nx - 1 {
            // corners counter-clockwise from (i, j): bottom-left, bottom-right, top-right,
            // top-left; edges bottom, right, top, left
            let c = [
                above(i, j),
                above(i, j + 1),
                above(i + 1, j + 1),
                above(i + 1, j),
            ];
            let e = [h(i, j), v(i, j + 1), h(i + 1, j), v(i, j)];
            let crossed: Vec<usize> = (0..4).filter(|&k| c[k] != c[(k + 1) % 4]).collect();
            match crossed.as_slice() {
                [a, b] => segments.push((e[*a], e[*b])),
                [_, _, _, _] => {
                    let mean = 0.25 * (at(i, j) + at(i, j + 1) + at(i + 1, j + 1) + at(i + 1, j));
                    // centre above like corner 0: the line separates corners 1 and 3
                    if (mean >= level) == c[0] {
                        segments.push((e[0], e[1]));
                        segments.push((e[2], e[3]));
                    } else {
                        segments.push((e[3], e[0]));
                        segments.push((e[1], e[2]));
                    }
                }
                _ => {}
            }
        }
    }
    join(&segments)
        .into_iter()
        .map(|l| l.into_iter().map(point).collect())
        .collect()
}

/// Chains of segments that share edge points (each point is shared by at most two).
fn join(segments: &[(usize, usize)]) -> Vec<Vec<usize>> {
    use std::collections::HashMap;
    let mut by_point: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &(a, b)) in segments.iter().enumerate() {
        by_point.entry(a).or_default().push(k);
        by_point.entry(b).or_default().push(k);
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    // open lines start at a point used once; then the closed ones
    let mut starts: Vec<usize> = (0..segments.len()).collect();
    starts.sort_by_key(|&k| {
        let (a, b) = segments[k];
        usize::from(by_point[&a].len() > 1 && by_point[&b].len() > 1)
    });
    for k in starts {
        if used[k] {
            continue;
        }
        used[k] = true;
        let (a, b) = segments[k];
        let (mut first, mut last) = (a, b);
        if by_point[&a].len() > 1 && by_point[&b].len() == 1 {
            (first, last) = (b, a);
        }
        let mut line = vec![first, last];
        let mut at = last;
        loop {
            let next = by_point[&at].iter().copied().find(|&s| !used[s]);
            let Some(s) = next else { break };
            used[s] = true;
            let (p, q) = segments[s];
            at = if p == at { q } else { p };
            line.push(at);
        }
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_is_one_closed_line_on_the_circle() {
        let n = 41;
        let g: Vec<f64> = (0..n)
            .map(|k| -2.0 + 4.0 * k as f64 / (n - 1) as f64)
            .collect();
        let z: Vec<f64> = g
            .iter()
            .flat_map(|&y| g.iter().map(move |&x| x * x + y * y))
            .collect();
        let lines = contour(&g, &g, &z, 1.0);
        assert_eq!(lines.len(), 1);
        let l = &lines[0];
        assert_eq!(l.first(), l.last(), "closed");
        // linear interpolation of r² along an edge of length h = 0.1 errs in r by at
        // most h²/(8 r) ≈ 1.3e-3
        for &(x, y) in l {
            assert!(((x * x + y * y).sqrt() - 1.0).abs() < 2e-3, "{x} {y}");
        }
        assert!(l.len() > 40);
    }

    #[test]
    fn open_lines_end_at_the_grid_border_and_saddles_are_split() {
        // z = x y: level 0.5 gives two hyperbola branches in the first and third quadrant
        let g: Vec<f64> = (0..21).map(|k| -2.0 + 0.2 * k as f64).collect();
        let z: Vec<f64> = g
            .iter()
            .flat_map(|&y| g.iter().map(move |&x| x * y))
            .collect();
        let lines = contour(&g, &g, &z, 0.5);
        assert_eq!(lines.len(), 2);
        for l in &lines {
            assert_ne!(l.first(), l.last());
            for &(x, y) in l {
                // x y is bilinear, so its interpolation along an edge is exact
                assert!((x * y - 0.5).abs() < 1e-12);
            }
        }
    }
}
