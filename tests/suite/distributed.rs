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

#[test]
fn four_parallel_shards_merge_to_the_unsharded_summary() {
    let dir = common::temp_dir("distributed", "slurm");
    let scenario = Scenario::bundled("section_gust_length_sweep")
        .set("simulation.duration", 0.5)
        .write(&dir);
    let sharded = dir.join("sharded");
    let children: Vec<_> = (0..4)
        .map(|i| {
            script("shard.sbatch", &scenario, &sharded)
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
    let merged = script("merge.sbatch", &scenario, &sharded)
        .output()
        .unwrap();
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
