//! A real single-node Slurm cluster (Debian's slurm-wlm and munge, installed by
//! `.ci/setup-slurm.sh`): the shipped job-array script `cluster/slurm/montecarlo.sbatch` runs a
//! 200-unit sweep (curve, ideal sensor, 4 disturbance scales × 50 seeds) as 4 array tasks, a
//! dependent job merges the shards, and the merged summary is the single-process
//! `montecarlo --json` field for field (wall-clock timings aside) (docs/cluster.md).
//!
//! Needs root and apt-get (munged, slurmctld and slurmd run as root, with their sockets,
//! state and logs in a temporary folder, on ports 16817/16818). Where slurm-wlm cannot be
//! installed the test says so and passes, except under `CI=true`, where it fails. The daemons
//! it started are stopped by their pids when it ends, also when it fails.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::without_timing;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the repository folder")
}

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

fn out(cmd: &mut Command) -> Output {
    cmd.output()
        .unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"))
}

/// The daemons this test started, stopped (SIGTERM, then SIGKILL) by their pids on drop.
struct Daemons {
    children: Vec<(&'static str, Child)>,
    logs: PathBuf,
}

impl Daemons {
    fn start(&mut self, name: &'static str, cmd: &mut Command) {
        let log = std::fs::File::create(self.logs.join(format!("{name}.out"))).unwrap();
        let child = cmd
            .stdout(log.try_clone().unwrap())
            .stderr(log)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {name}: {e}"));
        self.children.push((name, child));
    }
}

impl Drop for Daemons {
    fn drop(&mut self) {
        for (name, child) in self.children.iter_mut().rev() {
            let _ = Command::new("kill").arg(child.id().to_string()).status();
            let until = Instant::now() + Duration::from_secs(10);
            while Instant::now() < until {
                if let Ok(Some(_)) = child.try_wait() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(100));
            }
            if !matches!(child.try_wait(), Ok(Some(_))) {
                eprintln!("slurm test: {name} ignored SIGTERM, killing it");
                let _ = child.kill();
                let _ = child.wait();
            }
        }
        if std::thread::panicking() {
            eprintln!("slurm test: daemon logs in {}", self.logs.display());
        }
    }
}

/// Polls `f` every 200 ms until it returns true; panics after `limit` (a hang guard, no
/// assertion on how long it took).
fn wait_for(what: &str, limit: Duration, mut f: impl FnMut() -> bool) {
    let until = Instant::now() + limit;
    while !f() {
        assert!(
            Instant::now() < until,
            "slurm test: gave up waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

const RUNS: &str = "50";
const MC_ARGS: &str = "--sensor ideal --set disturbance.scale=0,1,2,4";

#[test]
fn slurm_array_sweep_merges_to_the_single_run() {
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    let repo = repo();
    if is_root() && have("apt-get") {
        let s = out(&mut Command::new(repo.join(".ci/setup-slurm.sh")));
        assert!(
            s.status.success(),
            "setup-slurm.sh: {}",
            String::from_utf8_lossy(&s.stderr)
        );
    }
    let tools = ["munged", "slurmctld", "slurmd", "sbatch", "sinfo"];
    if !is_root() || tools.iter().any(|t| !have(t)) {
        let msg = "SKIPPED slurm test: slurm-wlm and munge cannot be installed here \
                   (needs root and apt-get: .ci/setup-slurm.sh)";
        assert!(!ci, "{msg} — but CI=true: failing");
        eprintln!("{msg}");
        return;
    }

    let tmp = std::env::temp_dir().join(format!("helinav-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    for d in ["munge", "state", "spool", "log", "jobs"] {
        std::fs::create_dir_all(tmp.join(d)).unwrap();
    }
    let host = String::from_utf8_lossy(&out(Command::new("hostname").arg("-s")).stdout)
        .trim()
        .to_string();
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let t = tmp.display();
    let socket = tmp.join("munge/munge.socket");
    let conf = tmp.join("slurm.conf");
    std::fs::write(
        &conf,
        format!(
            "ClusterName=helinav\nSlurmctldHost={host}\nSlurmUser=root\nSlurmdUser=root\n\
             AuthType=auth/munge\nAuthInfo=socket={sock}\nCredType=cred/munge\n\
             MpiDefault=none\nProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
             SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n\
             JobAcctGatherType=jobacct_gather/none\nSlurmctldPort=16817\nSlurmdPort=16818\n\
             StateSaveLocation={t}/state\nSlurmdSpoolDir={t}/spool\n\
             SlurmctldPidFile={t}/slurmctld.pid\nSlurmdPidFile={t}/slurmd.pid\n\
             SlurmctldLogFile={t}/log/slurmctld.log\nSlurmdLogFile={t}/log/slurmd.log\n\
             ReturnToService=2\n\
             NodeName={host} CPUs={cpus} RealMemory=2000 State=UNKNOWN\n\
             PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
            sock = socket.display()
        ),
    )
    .unwrap();

    let mut daemons = Daemons {
        children: Vec::new(),
        logs: tmp.join("log"),
    };
    daemons.start(
        "munged",
        Command::new("munged")
            .args(["--foreground", "--force"])
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--pid-file={t}/munge/munged.pid"))
            .arg(format!("--log-file={t}/log/munged.log"))
            .arg(format!("--seed-file={t}/munge/munged.seed")),
    );
    wait_for("munged's socket", Duration::from_secs(30), || {
        socket.exists()
    });
    for d in ["slurmctld", "slurmd"] {
        daemons.start(d, Command::new(d).arg("-D").env("SLURM_CONF", &conf));
    }
    let slurm = |tool: &str| {
        let mut c = Command::new(tool);
        c.env("SLURM_CONF", &conf).current_dir(&repo);
        c
    };
    wait_for("the node to be idle", Duration::from_secs(60), || {
        let o = slurm("sinfo").args(["-h", "-o", "%T"]).output();
        o.is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
    });

    let helinav = env!("CARGO_BIN_EXE_helinav");
    let scenario = repo.join("scenarios/curve.toml");
    let shards = tmp.join("sweep");
    let sub = out(slurm("sbatch")
        .args(["--parsable", "--array=1-4"])
        .arg(format!("--output={t}/jobs/mc-%A_%a.out"))
        .arg(repo.join("cluster/slurm/montecarlo.sbatch"))
        .env("HELINAV", helinav)
        .env("SCENARIO", &scenario)
        .env("RUNS", RUNS)
        .env("OUT", &shards)
        .env("MC_ARGS", MC_ARGS));
    assert!(
        sub.status.success(),
        "sbatch: {}",
        String::from_utf8_lossy(&sub.stderr)
    );
    let jid = String::from_utf8_lossy(&sub.stdout).trim().to_string();
    let summary = tmp.join("summary.json");
    // The dependent merge job, as docs/cluster.md gives it; sbatch --wait returns its exit code.
    let mut merge = slurm("sbatch")
        .args(["--wait", "--kill-on-invalid-dep=yes"])
        .arg(format!("--dependency=afterok:{jid}"))
        .arg(format!("--output={t}/jobs/merge.out"))
        .arg(format!(
            "--wrap={helinav} merge {} --json > {}",
            shards.display(),
            summary.display()
        ))
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut status = None;
    wait_for(
        "the array and the merge job",
        Duration::from_secs(600),
        || {
            status = merge.try_wait().unwrap();
            status.is_some()
        },
    );
    let logs = || {
        std::fs::read_dir(tmp.join("jobs"))
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .map(|e| std::fs::read_to_string(e.path()).unwrap_or_default())
                    .collect::<Vec<_>>()
                    .join("\n")
            })
            .unwrap_or_default()
    };
    assert!(
        status.unwrap().success(),
        "merge job failed; job logs:\n{}",
        logs()
    );

    // Each array task wrote its own shard: K from SLURM_ARRAY_TASK_ID.
    for k in 1..=4 {
        let p: Value = serde_json::from_str(
            &std::fs::read_to_string(shards.join(format!("shard-{k}-of-4.json"))).unwrap(),
        )
        .unwrap();
        assert_eq!(p["rows"].as_array().unwrap().len(), 50, "shard {k}");
    }
    let merged: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap())
        .unwrap_or_else(|e| panic!("summary.json: {e}; job logs:\n{}", logs()));

    let mut args = vec!["montecarlo", scenario.to_str().unwrap(), "--runs", RUNS];
    args.extend(MC_ARGS.split(' '));
    args.push("--json");
    let single = out(Command::new(helinav).args(&args));
    assert!(
        single.status.success(),
        "{}",
        String::from_utf8_lossy(&single.stderr)
    );
    let single: Value = serde_json::from_slice(&single.stdout).unwrap();
    assert_eq!(single["grid"].as_array().unwrap().len(), 4);
    assert_eq!(without_timing(&merged), without_timing(&single));

    drop(daemons);
    let _ = std::fs::remove_dir_all(&tmp);
}
