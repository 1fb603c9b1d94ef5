"""The sweep engine (python/cheetahrpc/sweep.py) on a local Dask cluster: what the key covers, jobs files, the
real cheetah-run through a sweep (results, a bad option recorded and retried once, the table and its
provenance), resume (a rerun runs no finished job; a torn record runs again), every kind of failure of a
stand-in program (crash, no JSON, timeout, an error in the JSON, a fall as a result, a flaky job that passes on
its retry) and a worker with another build refused before anything runs."""
import csv
import json
import os
import shutil
import stat
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
CHEETAH_RUN = os.path.join(BUILD, "bin", "cheetah-run")
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import sweep  # noqa: E402

STAND = ["--gait", "stand", "--duration", "0.3"]


@pytest.fixture(scope="module")
def client():
    c = sweep.local_client(2)
    yield c
    cluster = c.cluster
    c.close()
    cluster.close()


def read_table(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def make_tree(tmp_path, script):
    """A checkout-like folder: build/bin/prog (a shell script) and config/ (what the key hashes)."""
    bindir = tmp_path / "build" / "bin"
    bindir.mkdir(parents=True)
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "robot.yaml").write_text("mass: 9\n")
    prog = bindir / "prog"
    prog.write_text("#!/bin/sh\n" + script)
    prog.chmod(prog.stat().st_mode | stat.S_IXUSR)
    return str(prog)


# ------------------------------------------------------------------------------------------------ the key
def test_key_covers_arguments_binary_config_and_yaml_inputs(tmp_path):
    prog = make_tree(tmp_path, "exit 0\n")
    root = str(tmp_path)
    (tmp_path / "scen.yaml").write_text("terrain: flat\n")
    v = sweep.build_version(prog, root)
    assert v["commit"] == "unknown" and v["config_sha256"] != "none"
    base = sweep.job_key(["--seed", "1", "--scenario", "scen.yaml"], v, root)
    assert base == sweep.job_key(["--seed", "1", "--scenario", "scen.yaml", "--json"], v, root)  # --json is added
    assert base != sweep.job_key(["--seed", "2", "--scenario", "scen.yaml"], v, root)
    assert base != sweep.job_key(["--scenario", "scen.yaml", "--seed", "1"], v, root)   # order is an argument
    (tmp_path / "scen.yaml").write_text("terrain: rough\n")                             # an input's contents
    assert base != sweep.job_key(["--seed", "1", "--scenario", "scen.yaml"], v, root)
    (tmp_path / "scen.yaml").write_text("terrain: flat\n")
    assert base == sweep.job_key(["--seed", "1", "--scenario", "scen.yaml"], v, root)
    (tmp_path / "config" / "robot.yaml").write_text("mass: 10\n")                       # the config folder
    v2 = sweep.build_version(prog, root)
    assert v2["config_sha256"] != v["config_sha256"]
    assert base != sweep.job_key(["--seed", "1", "--scenario", "scen.yaml"], v2, root)
    with open(prog, "a") as f:                                                         # the binary's bytes
        f.write("# rebuilt\n")
    v3 = sweep.build_version(prog, root)
    assert v3["binary_sha256"] != v2["binary_sha256"]
    assert sweep.job_key(["--seed", "1"], v3, root) != sweep.job_key(["--seed", "1"], v2, root)
    assert sweep.job_key(["--seed", "1"], dict(v3, commit="abc"), root) != sweep.job_key(["--seed", "1"], v3, root)


def test_version_of_this_checkout_names_the_commit():
    v = sweep.build_version(CHEETAH_RUN, ROOT)
    assert len(v["commit"]) == 40 and len(v["binary_sha256"]) == 64
    assert sweep.config_dir(CHEETAH_RUN) == os.path.join(ROOT, "config")


# ------------------------------------------------------------------------------------------------ jobs files
def test_jobs_files(tmp_path):
    txt = tmp_path / "jobs.txt"
    txt.write_text("# a comment\n--gait stand --duration 0.3\n\n--gait trot --timeline '0:0.5:0:0' # the end\n")
    assert sweep.load_jobs(str(txt)) == [STAND, ["--gait", "trot", "--timeline", "0:0.5:0:0"]]
    y = tmp_path / "grid.yaml"
    y.write_text("base: [--gait, trot, --rpc-latency-ms, 20]\njobs: [[--terrain, flat], [--terrain, rough]]\n"
                 "grid:\n  --vx: [0.5, 1.0]\n  --seed: [1, 2]\n")
    jobs = sweep.load_jobs(str(y))
    assert len(jobs) == 8
    assert jobs[0] == ["--gait", "trot", "--rpc-latency-ms", "20", "--terrain", "flat", "--vx", "0.5", "--seed", "1"]
    assert jobs[-1] == ["--gait", "trot", "--rpc-latency-ms", "20", "--terrain", "rough", "--vx", "1.0", "--seed", "2"]
    y.write_text("bsae: [--gait, trot]\n")
    with pytest.raises(sweep.JobsFileError, match="grid.yaml: unknown key bsae"):
        sweep.load_jobs(str(y))
    y.write_text("grid: {--vx: []}\n")
    with pytest.raises(sweep.JobsFileError, match="grid"):
        sweep.load_jobs(str(y))
    empty = tmp_path / "empty.txt"
    empty.write_text("# nothing\n")
    with pytest.raises(sweep.JobsFileError, match="no jobs"):
        sweep.load_jobs(str(empty))


# ------------------------------------------------------------------------------------------------ real runs
def test_real_sweep_records_results_and_failures_and_resumes(client, tmp_path):
    out = str(tmp_path / "sw")
    jobs = [STAND + ["--seed", "1"], STAND + ["--seed", "2"], ["--no-such-option"]]
    s = sweep.run_sweep(jobs, out, CHEETAH_RUN, client, root=ROOT, timeout=60, progress=False, log=lambda m: None)
    assert (s["jobs"], s["executed"], s["done"], s["failed"], s["skipped"]) == (3, 3, 2, 1, 0)
    rows = read_table(s["table"])
    assert [r["args"] for r in rows] == [" ".join(sweep.job_args(j)) for j in jobs]
    for r in rows[:2]:
        assert r["status"] == "done" and r["attempts"] == "1" and r["fell"] == "false" and r["rc"] == "0"
        assert float(r["duration_s"]) > 0.25 and float(r["wall_s"]) > 0
        assert r["host"] and r["worker"] and r["load_1m_start"] and r["started_utc"]
        assert len(r["commit"]) == 40 and r["binary_sha256"] == sweep.file_sha256(CHEETAH_RUN)
    bad = rows[2]
    assert bad["status"] == "failed" and bad["attempts"] == "2" and bad["rc"] == "2"
    assert "exit status 2 (bad usage): cheetah-run: unknown argument '--no-such-option'" in bad["error"]
    assert "unknown argument" in bad["earlier_errors"] and bad["duration_s"] == ""
    store = sweep.ResultStore(out)
    rec = store.load(rows[2]["key"])
    assert [a["attempt"] for a in rec["attempts"]] == [1, 2] and rec["attempts"][0]["stderr_tail"]

    # A rerun runs no finished job: their records stay as they were; the failed one runs (twice) again.
    stamps = {r["key"]: os.stat(store.path(r["key"])).st_mtime_ns for r in rows}
    s2 = sweep.run_sweep(jobs, out, CHEETAH_RUN, client, root=ROOT, timeout=60, progress=False, log=lambda m: None)
    assert (s2["skipped"], s2["executed"], s2["failed"]) == (2, 1, 1)
    for r in rows[:2]:
        assert os.stat(store.path(r["key"])).st_mtime_ns == stamps[r["key"]]
    assert len(store.load(rows[2]["key"])["attempts"]) == 4          # the earlier attempts are kept

    # A torn record (a crash mid-write of some other tool) is not a result: that job runs again.
    with open(store.path(rows[0]["key"]), "w") as f:
        f.write('{"key": ')
    s3 = sweep.run_sweep(jobs[:2], out, CHEETAH_RUN, client, root=ROOT, timeout=60, progress=False,
                         log=lambda m: None)
    assert (s3["skipped"], s3["executed"], s3["done"]) == (1, 1, 1)
    assert store.load(rows[0]["key"])["status"] == "done"
    assert len(read_table(s3["table"])) == 2                          # the table is this sweep's jobs only


# ------------------------------------------------------------------------------------------------ failures
STANDIN = r"""
case "$1" in
  ok) echo '{"fell": false, "vx_rmse": 0.1}' ;;
  fell) echo 'starting'; echo '{"fell": true, "time_to_fall_s": 1.5}'; exit 3 ;;
  crash) echo 'about to crash' >&2; kill -SEGV $$ ;;
  nojson) echo 'no json here'; exit 0 ;;
  error) echo '{"error": "a bad scenario", "duration_s": 0.1}'; echo 'prog: a bad scenario' >&2; exit 1 ;;
  sleep) sleep 30 ;;
  flaky) if [ -e "$2" ]; then echo '{"fell": false}'; else : > "$2"; echo 'prog: first time' >&2; exit 1; fi ;;
esac
"""


def test_every_failure_is_recorded_and_retried_once(client, tmp_path):
    prog = make_tree(tmp_path, STANDIN)
    marker = str(tmp_path / "flaky.marker")
    jobs = [["ok"], ["fell"], ["crash"], ["nojson"], ["error"], ["sleep"], ["flaky", marker]]
    logs = []
    s = sweep.run_sweep(jobs, str(tmp_path / "sw"), prog, client, root=str(tmp_path), timeout=1.0, progress=False,
                        log=logs.append)
    rows = {r["args"].split()[0]: r for r in read_table(s["table"])}
    assert (s["done"], s["failed"]) == (3, 4)
    assert rows["ok"]["status"] == "done" and rows["ok"]["attempts"] == "1" and rows["ok"]["vx_rmse"] == "0.1"
    assert rows["fell"]["status"] == "done" and rows["fell"]["rc"] == "3" and rows["fell"]["fell"] == "true"
    assert rows["flaky"]["status"] == "done" and rows["flaky"]["attempts"] == "2"
    assert "exit status 1 (error): prog: first time" in rows["flaky"]["earlier_errors"]
    expect = {"crash": "killed by signal SIGSEGV", "nojson": "exit status 0 but no JSON object",
              "error": "exit status 1: a bad scenario", "sleep": "timed out after 1 s"}
    for name, msg in expect.items():
        r = rows[name]
        assert r["status"] == "failed" and r["attempts"] == "2", name
        assert msg in r["error"] and msg in r["earlier_errors"], (name, r["error"])
        assert r["vx_rmse"] == "" and r["fell"] == "", name           # a failed run has no metrics in the table
    assert rows["crash"]["stderr_tail"] == "about to crash"
    rec = sweep.ResultStore(str(tmp_path / "sw")).load(rows["error"]["key"])
    assert rec["attempts"][0]["partial_metrics"] == {"error": "a bad scenario", "duration_s": 0.1}
    assert sum("retrying" in m for m in logs) == 5


def test_a_worker_with_another_build_is_refused(client, tmp_path):
    prog = make_tree(tmp_path, STANDIN)
    spec = {"args": ["ok"], "binary": prog, "binary_rel": os.path.relpath(prog, str(tmp_path)), "root": str(tmp_path),
            "version": dict(sweep.build_version(prog, str(tmp_path)), binary_sha256="0" * 64), "timeout": 5}
    rec = sweep.run_job(spec, 1)                                      # outside a worker: no worker named
    assert rec["status"] == "failed" and "differs from the sweep's binary" in rec["error"] and rec["worker"] is None
    with pytest.raises(sweep.ClusterError, match="differs from the sweep's binary"):
        sweep.check_cluster(client, spec)
    spec["version"] = sweep.build_version(prog, str(tmp_path))
    (tmp_path / "config" / "extra.yaml").write_text("x: 1\n")
    assert "config folder" in sweep.run_job(spec, 1)["error"]
    # A checkout at another path on a worker's machine: CHEETAH_SWEEP_ROOT names it there.
    other = tmp_path / "elsewhere"
    shutil.copytree(str(tmp_path / "build"), str(other / "build"))
    shutil.copytree(str(tmp_path / "config"), str(other / "config"))
    spec["version"] = sweep.build_version(prog, str(tmp_path))
    spec["root"] = "/nonexistent/checkout"
    os.environ[sweep.ROOT_ENV] = str(other)
    try:
        rec = sweep.run_job(spec, 1)
    finally:
        del os.environ[sweep.ROOT_ENV]
    assert rec["status"] == "done", rec["error"]
    assert json.loads(json.dumps(rec))["metrics"] == {"fell": False, "vx_rmse": 0.1}


def test_one_sweep_per_folder_at_a_time(client, tmp_path):
    prog = make_tree(tmp_path, STANDIN)
    held = sweep.ResultStore(str(tmp_path / "sw")).lock()
    try:
        with pytest.raises(sweep.StoreBusyError, match="another sweep is using"):
            sweep.run_sweep([["ok"]], str(tmp_path / "sw"), prog, client, root=str(tmp_path), progress=False,
                            log=lambda m: None)
    finally:
        held.close()
    s = sweep.run_sweep([["ok"]], str(tmp_path / "sw"), prog, client, root=str(tmp_path), progress=False,
                        log=lambda m: None)
    assert s["done"] == 1


# ------------------------------------------------------------------------------------------------ the CLI
def test_command_line(tmp_path):
    cli = [sys.executable, os.path.join(ROOT, "scripts", "sweep.py")]
    jobs = tmp_path / "jobs.txt"
    jobs.write_text(" ".join(STAND) + "\n--no-such-option\n")
    out = str(tmp_path / "sw")
    p = subprocess.run(cli + [str(jobs), "--out", out, "--build", BUILD, "--jobs", "2"], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, timeout=120)
    assert p.returncode == 1, p.stderr                                 # a job failed after its retry
    assert "2 jobs, 0 done already, 2 to run" in p.stderr and "1 done, 1 failed, 0 skipped" in p.stderr
    assert "sweep: 100%" in p.stderr                                   # the progress bar
    os.remove(os.path.join(out, "results.csv"))
    p = subprocess.run(cli + ["--out", out, "--table-only"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       text=True, timeout=60)
    assert p.returncode == 0 and [r["status"] for r in read_table(p.stdout.strip())] == ["done", "failed"]
    bad = tmp_path / "bad.yaml"
    bad.write_text("grid: [--vx]\n")
    p = subprocess.run(cli + [str(bad), "--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=60)
    assert p.returncode == 2 and "bad.yaml: grid" in p.stderr
