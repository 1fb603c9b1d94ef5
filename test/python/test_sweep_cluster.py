"""The acceptance test of the sweep engine (docs/sweeps.md): a `dask scheduler` and two `dask worker` processes
on 127.0.0.1, and scripts/sweep.py --scheduler against them with the real cheetah-run.  Jobs spread over both
workers; a worker killed (SIGKILL) while it runs a known long job loses no job (the job is recorded with the
lost worker and run again on the other); a rerun executes no finished job."""
import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
SWEEP = os.path.join(ROOT, "scripts", "sweep.py")
STAND = "--gait stand --duration 0.3"
# About 4 s of wall time on this machine (2 cores, shared): long enough to be killed in, short enough to rerun.
LONG_SEED = "4242"
LONG = f"--gait trot --vx 0.5 --duration 12 --rpc-latency-ms 10 --seed {LONG_SEED}"


def env():
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([os.path.join(ROOT, "python"), e.get("PYTHONPATH", "")])
    return e


def ppid(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("PPid:"):
                return int(line.split()[1])
    return None


def find_process(word):
    """The pid of a cheetah-run process whose arguments contain `word`, or None."""
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        if argv and argv[0].endswith(b"cheetah-run") and word.encode() in argv:
            return int(d)
    return None


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A scheduler and workers w1, w2 (one thread each, no nanny: the worker is the process a kill ends),
    everything on 127.0.0.1 with the HTTP servers on 127.0.0.1 too."""
    d = tmp_path_factory.mktemp("cluster")
    sched_file = str(d / "scheduler.json")
    procs = {}
    e = dict(env(), DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES="0")
    procs["scheduler"] = subprocess.Popen(
        [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
         "--no-dashboard", "--dashboard-address", "127.0.0.1:0", "--scheduler-file", sched_file],
        cwd=str(d), env=e, stdout=open(str(d / "scheduler.log"), "w"), stderr=subprocess.STDOUT)
    try:
        t0 = time.monotonic()
        while not os.path.exists(sched_file) and time.monotonic() - t0 < 60:
            assert procs["scheduler"].poll() is None, (d / "scheduler.log").read_text()
            time.sleep(0.1)
        time.sleep(0.2)
        with open(sched_file) as f:
            address = json.load(f)["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for name in ("w1", "w2"):
            procs[name] = subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--host", "127.0.0.1",
                 "--no-dashboard", "--dashboard-address", "127.0.0.1:0", "--no-nanny", "--nthreads", "1",
                 "--name", name, "--local-directory", str(d / name)],
                cwd=str(d), env=env(), stdout=open(str(d / f"{name}.log"), "w"), stderr=subprocess.STDOUT)
        from distributed import Client
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        yield {"address": address, "procs": procs, "dir": d}
    finally:
        for name in ("w1", "w2", "scheduler"):
            p = procs.get(name)
            if p is not None and p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


def sweep_cmd(jobs_file, out, address):
    return [sys.executable, SWEEP, str(jobs_file), "--out", str(out), "--build", BUILD, "--scheduler", address,
            "--no-progress", "--timeout", "120"]


def table(out):
    with open(os.path.join(str(out), "results.csv"), newline="") as f:
        return list(csv.DictReader(f))


def test_scheduler_and_two_workers(cluster, tmp_path):
    address, procs = cluster["address"], cluster["procs"]

    # 1. Jobs spread over both workers.
    jobs_a = tmp_path / "a.txt"
    jobs_a.write_text("".join(f"{STAND} --seed {s}\n" for s in range(1, 7)))
    p = subprocess.run(sweep_cmd(jobs_a, tmp_path / "a", address), cwd=ROOT, env=env(), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=180)
    assert p.returncode == 0, p.stdout
    rows = table(tmp_path / "a")
    assert len(rows) == 6 and all(r["status"] == "done" for r in rows), p.stdout
    assert {r["worker_name"] for r in rows} == {"w1", "w2"}, [r["worker_name"] for r in rows]
    assert all(r["worker"].startswith("tcp://127.0.0.1:") and r["load_1m_start"] for r in rows)

    # 2. The worker running the long job is killed: no job is lost; the long one records the lost worker and
    #    is run again on the other worker.
    jobs_b = tmp_path / "b.txt"
    jobs_b.write_text(f"{LONG}\n" + "".join(f"{STAND} --seed {s}\n" for s in range(11, 15)))
    out_b = tmp_path / "b"
    sw = subprocess.Popen(sweep_cmd(jobs_b, out_b, address), cwd=ROOT, env=env(), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
    try:
        t0, pid = time.monotonic(), None
        while pid is None and time.monotonic() - t0 < 120 and sw.poll() is None:
            pid = find_process(LONG_SEED)
            time.sleep(0.02)
        assert pid is not None, "the long job never started"
        worker_pid = ppid(pid)
        victim = next(n for n in ("w1", "w2") if procs[n].pid == worker_pid)
        survivor = "w2" if victim == "w1" else "w1"
        procs[victim].send_signal(signal.SIGKILL)
        procs[victim].wait()
        try:
            os.kill(pid, signal.SIGKILL)   # the dead worker's cheetah-run would run on to its end
        except ProcessLookupError:
            pass
        out, _ = sw.communicate(timeout=180)
    finally:
        if sw.poll() is None:
            sw.kill()
            sw.wait()
    assert sw.returncode == 0, out
    rows = table(out_b)
    assert len(rows) == 5 and all(r["status"] == "done" for r in rows), out
    long_row = rows[0]
    assert LONG_SEED in long_row["args"] and long_row["attempts"] == "2", out
    assert f"({victim}) died while it held the job" in long_row["earlier_errors"], long_row["earlier_errors"]
    assert long_row["worker_name"] == survivor and long_row["fell"] == "false"
    assert float(long_row["duration_s"]) > 11.9

    # 3. A rerun executes no finished job: every record stays as it was.
    store = os.path.join(str(out_b), "jobs")
    before = {f: open(os.path.join(store, f), "rb").read() for f in os.listdir(store)}
    p = subprocess.run(sweep_cmd(jobs_b, out_b, address), cwd=ROOT, env=env(), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=180)
    assert p.returncode == 0, p.stdout
    assert "5 jobs, 5 done already, 0 to run" in p.stdout and "0 done, 0 failed, 5 skipped" in p.stdout, p.stdout
    assert {f: open(os.path.join(store, f), "rb").read() for f in os.listdir(store)} == before
