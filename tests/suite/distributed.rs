//! Campaigns spread over processes (issue 11 § 4): the Slurm scripts of `examples/slurm/` run
//! as 4 parallel shard processes (the array task's environment set by hand), then the merge
//! script; the merged `sweep_summary.json` and `.csv` must equal the unsharded run's byte for
//! byte. The Kubernetes Indexed Job of `examples/kubernetes/` is checked for the same shard
//! arithmetic (its completions and the `--shard` it passes).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::common;
use crate::common::Scenario;

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn script(name: &str, scenario: &Path, out: &Path) -> Command {
    let mut c = Command::new("bash");
    c.arg(manifest().join("examples/slurm").join(name))
        .env("DOUBLET", env!("CARGO_BIN_EXE_doublet"))
        .env("SCENARIO", scenario)
        .env("OUT", out);
    c
}

/// `scenario` run as 4 parallel Slurm shard processes (shard.sbatch) merged by merge.sbatch
/// into `dir/sharded`, and unsharded into `dir/direct`: the two folders.
fn sharded_and_direct(dir: &Path, scenario: &Path) -> (PathBuf, PathBuf) {
    let sharded = dir.join("sharded");
    let children: Vec<_> = (0..4)
        .map(|i| {
            script("shard.sbatch", scenario, &sharded)
                .env("SLURM_ARRAY_TASK_ID", i.to_string())
                .env("SLURM_ARRAY_TASK_COUNT", "4")
                .stdout(Stdio::null())
                .spawn()
                .expect("bash")
        })
        .collect();
    for mut child in children {
        assert!(child.wait().unwrap().success(), "a shard failed");
    }
    let merged = script("merge.sbatch", scenario, &sharded).output().unwrap();
    assert!(
        merged.status.success(),
        "{}",
        String::from_utf8_lossy(&merged.stderr)
    );
    let direct = dir.join("direct");
    common::doublet_ok([
        "run".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        direct.as_os_str(),
    ]);
    (sharded, direct)
}

#[test]
fn four_parallel_shards_merge_to_the_unsharded_summary() {
    let dir = common::temp_dir("distributed", "slurm");
    let scenario = Scenario::bundled("section_gust_length_sweep")
        .set("simulation.duration", 0.5)
        .write(&dir);
    let (sharded, direct) = sharded_and_direct(&dir, &scenario);
    for file in ["sweep_summary.json", "sweep_summary.csv"] {
        let a = std::fs::read(sharded.join(file)).unwrap();
        let b = std::fs::read(direct.join(file)).unwrap();
        assert!(
            a == b,
            "{file}: the merged summary differs from the unsharded one"
        );
    }
    // Without the array's environment the script says what it needs.
    let bare = script("shard.sbatch", &scenario, &sharded)
        .output()
        .unwrap();
    assert!(!bare.status.success());
    assert!(String::from_utf8_lossy(&bare.stderr).contains("run as a Slurm job array"));
}

#[test]
fn the_kubernetes_job_shards_by_its_completion_index() {
    let yaml =
        std::fs::read_to_string(manifest().join("examples/kubernetes/campaign.yaml")).unwrap();
    let completions = yaml
        .lines()
        .find_map(|l| l.trim().strip_prefix("completions:"))
        .map(|v| v.trim().to_string())
        .expect("completions");
    assert!(yaml.contains("completionMode: Indexed"));
    assert!(
        yaml.contains(&format!("value: \"{completions}\"")),
        "SHARDS = completions"
    );
    assert!(yaml.contains("--shard \"$JOB_COMPLETION_INDEX/$SHARDS\""));
    assert!(yaml.contains("[\"doublet\", \"sweep-summary\", \"/data/campaign\"]"));
}

/// The examples' 100 000-case campaign (scenarios/gust_campaign_100k.toml, the default of the
/// Slurm scripts and the Kubernetes Job): the file itself is valid (a shard of 1/1000 of it
/// expanded: 100 cases of 100 000, batchable); and a smaller grid of it (3 gradients x 2 signs
/// x 3 airspeeds, 0.3 s) through the Slurm scripts as 4 parallel shards and the merge gives
/// the unsharded run's sweep summary, results table and loads envelope byte for byte.
#[test]
fn the_100k_campaign_example_merges_to_the_unsharded_run() {
    let file = manifest().join("scenarios/gust_campaign_100k.toml");
    let sweep = doublet::input::sweep::load_selected(
        &file,
        Some(doublet::pipeline::sweep::Shard {
            index: 7,
            count: 1000,
        }),
    )
    .unwrap()
    .unwrap();
    assert_eq!((sweep.cases_total, sweep.cases.len()), (100_000, 100));
    assert!(
        sweep
            .cases
            .iter()
            .all(|c| c.index % 1000 == 7 && doublet::pipeline::campaign::batchable(&c.case))
    );
    for f in ["examples/slurm/shard.sbatch", "examples/slurm/submit.sh"] {
        let text = std::fs::read_to_string(manifest().join(f)).unwrap();
        assert!(text.contains("scenarios/gust_campaign_100k.toml"), "{f}");
    }
    let yaml =
        std::fs::read_to_string(manifest().join("examples/kubernetes/campaign.yaml")).unwrap();
    assert!(yaml.contains("doublet run /scenarios/gust_campaign_100k.toml"));

    let dir = common::temp_dir("distributed", "campaign_100k");
    let scenario = Scenario::bundled("gust_campaign_100k")
        .set("simulation.duration", 0.3)
        .remove("sweep")
        .add_table(
            "sweep",
            "grid = { \"gust.gradient\" = [9.0, 50.0, 107.0], \"gust.sign\" = [1, -1], \
             \"flight.airspeed\" = [101.0, 116.0, 132.0] }",
        )
        .write(&dir);
    let (sharded, direct) = sharded_and_direct(&dir, &scenario);
    let mut files = vec![
        "sweep_summary.json",
        "sweep_summary.csv",
        "results.csv",
        "loads_envelope.json",
        "loads_envelope.csv",
        "potato_root.svg",
        "potato_mid.svg",
    ];
    if cfg!(feature = "arrow") {
        files.push("results.arrow");
    }
    for file in files {
        let a = std::fs::read(sharded.join(file)).unwrap();
        let b = std::fs::read(direct.join(file)).unwrap();
        assert!(
            a == b,
            "{file}: the merged file differs from the unsharded one"
        );
    }
    let summary = common::read_json(&direct.join("sweep_summary.json"));
    assert_eq!(summary["cases_run"], 18);
    // No case folders: the shards and the run wrote files only.
    for d in [&sharded, &direct] {
        assert!(
            std::fs::read_dir(d)
                .unwrap()
                .all(|e| e.unwrap().file_type().unwrap().is_file())
        );
    }
}
