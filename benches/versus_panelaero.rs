//! doublet against PanelAero's DLM on the same 1600-element mesh and (M, k) = (0.5, 0.3)
//! (issue 24, "the DPM at 1600 elements"), as whole processes side by side in one run:
//! `doublet aero --no-files benches/scenarios/<case>_1600.toml` and
//! `python3 tools/panelaero_speed.py <case>` (PanelAero's VLM + quartic DLM matrix and the
//! solve for the same modes), in turn A B A B after one warm-up of each, so a drift of the
//! machine's speed hits both. Prints per case the median wall and CPU (user + system, of the
//! process and its children) seconds of each, and the median of the pairwise ratios
//! PanelAero / doublet.
//!
//! `DOUBLET_PANELAERO_PYTHON=/path/to/venv/bin/python cargo bench --bench versus_panelaero`
//! (a Python with `panelaero`, numpy and scipy; without it the bench says so and stops).
//! `DOUBLET_VERSUS_RUNS` sets the pairs (default 5).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// Wall and CPU seconds of one whole process (CPU from the kernel's accounting of the
/// reaped child: getrusage(RUSAGE_CHILDREN) before and after).
fn timed(command: &mut Command) -> (f64, f64) {
    let cpu = || {
        let mut usage = std::mem::MaybeUninit::<Rusage>::zeroed();
        // SAFETY: getrusage fills the struct it is given; RUSAGE_CHILDREN = -1.
        unsafe { getrusage(-1, usage.as_mut_ptr()) };
        let u = unsafe { usage.assume_init() };
        let s = |t: [i64; 2]| t[0] as f64 + t[1] as f64 * 1e-6;
        s(u.utime) + s(u.stime)
    };
    let (c0, t0) = (cpu(), Instant::now());
    let out = command.output().expect("start the process");
    let wall = t0.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{command:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (wall, cpu() - c0)
}

/// The leading fields of Linux's `struct rusage` (x86_64 / aarch64: two timevals of i64).
#[repr(C)]
struct Rusage {
    utime: [i64; 2],
    stime: [i64; 2],
    rest: [i64; 14],
}

unsafe extern "C" {
    fn getrusage(who: i32, usage: *mut Rusage) -> i32;
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let Ok(python) = std::env::var("DOUBLET_PANELAERO_PYTHON") else {
        println!("DOUBLET_PANELAERO_PYTHON is not set (a Python with panelaero): nothing timed");
        return;
    };
    let runs: usize = std::env::var("DOUBLET_VERSUS_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doublet = env!("CARGO_BIN_EXE_doublet");
    println!(
        "{:<12} {:>22} {:>22} {:>26}",
        "1600, M 0.5",
        "doublet wall / CPU s",
        "PanelAero wall / CPU s",
        "PanelAero/doublet wall/CPU"
    );
    for case in ["planar_wing", "t_tail"] {
        let scenario = root.join(format!("benches/scenarios/{case}_1600.toml"));
        let mut ours = Command::new(doublet);
        ours.args(["aero", "--no-files"]).arg(&scenario);
        let mut theirs = Command::new(&python);
        theirs.arg(root.join("tools/panelaero_speed.py")).arg(case);
        timed(&mut ours);
        timed(&mut theirs);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for _ in 0..runs {
            a.push(timed(&mut ours));
            b.push(timed(&mut theirs));
        }
        let wall_ratio = median(a.iter().zip(&b).map(|(a, b)| b.0 / a.0).collect());
        let cpu_ratio = median(a.iter().zip(&b).map(|(a, b)| b.1 / a.1).collect());
        let m = |v: &[(f64, f64)], f: fn(&(f64, f64)) -> f64| median(v.iter().map(f).collect());
        println!(
            "{case:<12} {:>10.3} / {:<9.3} {:>10.3} / {:<9.3} {:>12.1}x / {:.1}x",
            m(&a, |t| t.0),
            m(&a, |t| t.1),
            m(&b, |t| t.0),
            m(&b, |t| t.1),
            wall_ratio,
            cpu_ratio
        );
    }
}
