//! The time loop of many cases of one discrete model at once: a block of [`BLOCK`] cases, one
//! column each, advances as
//!
//! ```text
//! [X_{k+1}]   [Φ]         [Γ]
//! [ Y_k   ] = [C] X_k  +  [D] U_k          (X: n x BLOCK, U: m x BLOCK, Y: p x BLOCK)
//! ```
//!
//! the zero-order-hold recursion of [`super::simulate`] ([`super::integrate`]) with a matrix of
//! states, so its cost is that of a small matrix product instead of one matrix-vector product
//! (and its allocations) per case and step. Nothing is stored: each step's outputs go to the
//! caller's `observe`, which keeps what it wants (peaks, [`crate::pipeline::campaign`]).
//!
//! Bit for bit the per-case loop: nalgebra's `DMatrix * DVector` (`gemv`, no FMA) forms every
//! element as `((a_0 x_0 + a_1 x_1) + a_2 x_2) + ...`, in column order, and the step adds the
//! two products, `(Φ x) + (Γ u)`; the kernel below forms each element of the product in the
//! same order with the same IEEE operations (Rust never contracts a multiply and an add into
//! an FMA), only many columns at a time and vectorised across them. The lanes of a vector
//! hold different cases, so the vector width (AVX-512, AVX2 or SSE2, chosen at run time)
//! changes no result.

use nalgebra::DMatrix;

use super::integrate::Discrete;

/// Cases per block (columns of X): one AVX-512 vector, two AVX2 vectors of f64.
pub const BLOCK: usize = 8;

/// Rows of [Φ; C] formed together (register tile: TILE x BLOCK accumulators).
const TILE: usize = 8;

/// One block's columns: `[f64; BLOCK]` per row (a state, input or output).
pub type Rows = [[f64; BLOCK]];

/// The stacked matrices [Φ; C] and [Γ; D] of one discrete model, padded with zero rows to a
/// multiple of the tile, stored tile by tile, column by column within a tile (the TILE
/// entries of one column of a tile contiguous), the order the kernel reads them.
#[derive(Debug, Clone)]
pub struct Stacked {
    /// States, inputs, outputs.
    pub n: usize,
    pub m: usize,
    pub p: usize,
    /// n + p rounded up to the tile.
    rows: usize,
    /// [Φ; C], rows x n: entry (r, j) at (r / TILE) n TILE + j TILE + r % TILE.
    mx: Vec<f64>,
    /// [Γ; D], rows x m, likewise.
    mu: Vec<f64>,
}

impl Stacked {
    /// From the discretisation of (A, B) and the output matrices C, D of the same model.
    pub fn new(discrete: &Discrete, c: &DMatrix<f64>, d: &DMatrix<f64>) -> Stacked {
        let (n, m, p) = (discrete.phi.nrows(), discrete.gamma.ncols(), c.nrows());
        assert!(
            discrete.phi.ncols() == n
                && discrete.gamma.nrows() == n
                && c.ncols() == n
                && d.nrows() == p
                && d.ncols() == m,
            "Stacked: the shapes of Φ, Γ, C, D disagree"
        );
        let rows = (n + p).div_ceil(TILE) * TILE;
        let mut mx = vec![0.0; rows * n];
        let mut mu = vec![0.0; rows * m];
        let at = |r: usize, j: usize, cols: usize| (r / TILE) * cols * TILE + j * TILE + r % TILE;
        for r in 0..n + p {
            for j in 0..n {
                mx[at(r, j, n)] = if r < n {
                    discrete.phi[(r, j)]
                } else {
                    c[(r - n, j)]
                };
            }
            for j in 0..m {
                mu[at(r, j, m)] = if r < n {
                    discrete.gamma[(r, j)]
                } else {
                    d[(r - n, j)]
                };
            }
        }
        Stacked {
            n,
            m,
            p,
            rows,
            mx,
            mu,
        }
    }
}

/// Runs one block from X = 0 over steps k = 0 ..= `steps`: at each k, `input(k, U)` fills the
/// inputs (m rows; unused columns left 0), `peaks` takes in the outputs (p rows), then
/// `observe(k, Y)` sees them and returns whether to go on; a `false` ends the loop after that
/// step's outputs, like `stop` in [`super::simulate::simulate`]. Returns the last k observed.
pub fn run_block(
    model: &Stacked,
    steps: usize,
    input: &mut dyn FnMut(usize, &mut Rows),
    peaks: &mut Peaks,
    observe: &mut dyn FnMut(usize, &Rows) -> bool,
) -> usize {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F (checked just above).
            return unsafe { run_block_avx512(model, steps, input, peaks, observe) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { run_block_avx2(model, steps, input, peaks, observe) };
        }
    }
    run_block_generic(model, steps, input, peaks, observe)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn run_block_avx512(
    model: &Stacked,
    steps: usize,
    input: &mut dyn FnMut(usize, &mut Rows),
    peaks: &mut Peaks,
    observe: &mut dyn FnMut(usize, &Rows) -> bool,
) -> usize {
    run_block_generic(model, steps, input, peaks, observe)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_block_avx2(
    model: &Stacked,
    steps: usize,
    input: &mut dyn FnMut(usize, &mut Rows),
    peaks: &mut Peaks,
    observe: &mut dyn FnMut(usize, &Rows) -> bool,
) -> usize {
    run_block_generic(model, steps, input, peaks, observe)
}

#[inline(always)]
fn run_block_generic(
    model: &Stacked,
    steps: usize,
    input: &mut dyn FnMut(usize, &mut Rows),
    peaks: &mut Peaks,
    observe: &mut dyn FnMut(usize, &Rows) -> bool,
) -> usize {
    let (n, m) = (model.n, model.m);
    let mut x = vec![[0.0f64; BLOCK]; n];
    let mut u = vec![[0.0f64; BLOCK]; m];
    let mut z = vec![[0.0f64; BLOCK]; model.rows];
    for k in 0..=steps {
        input(k, &mut u);
        stacked_product(model, &x, &u, &mut z);
        let y = &z[n..n + model.p];
        peaks.update(k, y);
        if !observe(k, y) {
            return k;
        }
        x.copy_from_slice(&z[..n]);
    }
    steps
}

/// The largest |y| of every output and its first step, per column, while a block runs
/// (`CaseRow::of`'s peaks: a NaN never is the largest).
#[derive(Debug, Clone)]
pub struct Peaks {
    pub max_abs: Vec<[f64; BLOCK]>,
    pub step: Vec<[usize; BLOCK]>,
}

impl Peaks {
    /// For `p` outputs: 0 at step 0 until a larger |y| comes.
    pub fn new(p: usize) -> Peaks {
        Peaks {
            max_abs: vec![[0.0; BLOCK]; p],
            step: vec![[0; BLOCK]; p],
        }
    }

    #[inline(always)]
    fn update(&mut self, k: usize, y: &Rows) {
        for ((row, best), step) in y.iter().zip(&mut self.max_abs).zip(&mut self.step) {
            for w in 0..BLOCK {
                let a = row[w].abs();
                let larger = a > best[w];
                best[w] = if larger { a } else { best[w] };
                step[w] = if larger { k } else { step[w] };
            }
        }
    }
}

/// Z = [Φ; C] X + [Γ; D] U, each element summed in column order (see the module doc).
#[inline(always)]
fn stacked_product(model: &Stacked, x: &Rows, u: &Rows, z: &mut Rows) {
    let (n, m) = (model.n, model.m);
    for r0 in (0..model.rows).step_by(TILE) {
        let px = product_tile(&model.mx[r0 * n..(r0 + TILE) * n], n, x);
        let pu = if m == 0 {
            // nalgebra's product with no columns: zeros, still added.
            [[0.0; BLOCK]; TILE]
        } else {
            product_tile(&model.mu[r0 * m..(r0 + TILE) * m], m, u)
        };
        for r in 0..TILE {
            for w in 0..BLOCK {
                z[r0 + r][w] = px[r][w] + pu[r][w];
            }
        }
    }
}

/// One tile (TILE rows, column by column: entry (r, j) at j TILE + r) of a matrix with
/// `cols` columns times `v` (`cols` rows): `a_r0 v_0`, then `+ a_rj v_j` for j = 1, 2, ...
/// (`cols` >= 1).
#[inline(always)]
fn product_tile(a: &[f64], cols: usize, v: &Rows) -> [[f64; BLOCK]; TILE] {
    let mut acc = [[0.0; BLOCK]; TILE];
    let a0: &[f64; TILE] = a[..TILE].try_into().expect("a whole tile");
    for r in 0..TILE {
        for w in 0..BLOCK {
            acc[r][w] = a0[r] * v[0][w];
        }
    }
    for (aj, vj) in a.chunks_exact(TILE).zip(v).take(cols).skip(1) {
        for r in 0..TILE {
            for w in 0..BLOCK {
                acc[r][w] += aj[r] * vj[w];
            }
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::integrate::zero_order_hold;
    use nalgebra::DVector;

    /// Deterministic values of both signs and several magnitudes (a small LCG).
    fn values(seed: u64, len: usize) -> Vec<f64> {
        let mut s = seed;
        (0..len)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10f64.powi((s % 5) as i32 - 2)
            })
            .collect()
    }

    /// Eight columns advanced together equal eight runs of the per-case recursion
    /// (`&phi * x + &gamma * u`, `&c * x + &d * u`, nalgebra) bit for bit, over a model whose
    /// state and output counts are not multiples of the tile.
    #[test]
    fn a_block_equals_the_per_case_recursion_bit_for_bit() {
        let (n, m, p, steps) = (7, 3, 11, 200);
        let mut a = DMatrix::from_vec(n, n, values(1, n * n));
        for i in 0..n {
            a[(i, i)] -= 3.0; // stable
        }
        let b = DMatrix::from_vec(n, m, values(2, n * m));
        let c = DMatrix::from_vec(p, n, values(3, p * n));
        let d = DMatrix::from_vec(p, m, values(4, p * m));
        let discrete = zero_order_hold(&a, &b, 0.01);
        let stacked = Stacked::new(&discrete, &c, &d);
        let inputs: Vec<Vec<f64>> = (0..BLOCK)
            .map(|w| values(10 + w as u64, m * (steps + 1)))
            .collect();
        let mut seen = vec![vec![Vec::new(); BLOCK]; steps + 1];
        let mut peaks = Peaks::new(p);
        let last = run_block(
            &stacked,
            steps,
            &mut |k, u| {
                for (j, row) in u.iter_mut().enumerate() {
                    for w in 0..BLOCK {
                        row[w] = inputs[w][k * m + j];
                    }
                }
            },
            &mut peaks,
            &mut |k, y| {
                for w in 0..BLOCK {
                    seen[k][w] = y.iter().map(|row| row[w]).collect();
                }
                true
            },
        );
        assert_eq!(last, steps);
        for w in 0..BLOCK {
            let mut x = DVector::<f64>::zeros(n);
            let mut best = vec![(0.0f64, 0usize); p];
            for k in 0..=steps {
                let u = DVector::from_column_slice(&inputs[w][k * m..(k + 1) * m]);
                let y = &c * &x + &d * &u;
                let bits = |v: &[f64]| v.iter().map(|e| e.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(y.as_slice()), bits(&seen[k][w]), "case {w}, step {k}");
                for (b, v) in best.iter_mut().zip(y.iter()) {
                    if v.abs() > b.0 {
                        *b = (v.abs(), k);
                    }
                }
                x = discrete.step(&x, &u);
            }
            for (i, b) in best.iter().enumerate() {
                assert_eq!(
                    (peaks.max_abs[i][w], peaks.step[i][w]),
                    *b,
                    "peak {i}, case {w}"
                );
            }
        }
    }

    /// `observe` returning false ends the loop at that step.
    #[test]
    fn observe_stops_the_loop() {
        let discrete = zero_order_hold(
            &DMatrix::from_element(1, 1, -1.0),
            &DMatrix::from_element(1, 1, 1.0),
            0.1,
        );
        let stacked = Stacked::new(
            &discrete,
            &DMatrix::from_element(1, 1, 1.0),
            &DMatrix::zeros(1, 1),
        );
        let mut calls = 0;
        let mut peaks = Peaks::new(1);
        let last = run_block(&stacked, 100, &mut |_, _| {}, &mut peaks, &mut |k, _| {
            calls += 1;
            k < 7
        });
        assert_eq!((last, calls), (7, 8));
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use crate::sim::integrate::zero_order_hold;

    /// `cargo test --release --lib batch_timing -- --ignored --nocapture`: ns per block-step
    /// of the bundled section's shape (22 states, 4 inputs, 17 outputs), the best of 7.
    #[test]
    #[ignore]
    fn batch_timing() {
        let (n, m, p, steps) = (22, 4, 17, 3000);
        let mut a = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 * 0.01);
        for i in 0..n {
            a[(i, i)] -= 5.0;
        }
        let b = DMatrix::from_fn(n, m, |i, j| (i + j) as f64 * 0.1);
        let c = DMatrix::from_fn(p, n, |i, j| (i * j % 5) as f64);
        let d = DMatrix::from_fn(p, m, |i, j| (i + 2 * j) as f64);
        let stacked = Stacked::new(&zero_order_hold(&a, &b, 0.0005), &c, &d);
        let mut best = f64::INFINITY;
        for _ in 0..7 {
            let t = std::time::Instant::now();
            for _ in 0..20 {
                let mut peaks = Peaks::new(p);
                run_block(
                    &stacked,
                    steps,
                    &mut |k, u| u[0] = [(k as f64 * 0.01).sin(); BLOCK],
                    &mut peaks,
                    &mut |_, _| true,
                );
            }
            best = best.min(t.elapsed().as_secs_f64() / (20.0 * (steps + 1) as f64));
        }
        println!(
            "batch: {:.1} ns per block-step of {BLOCK} cases",
            best * 1e9
        );
    }
}
