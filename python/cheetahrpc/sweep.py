"""The sweep engine: many `cheetah-run` jobs on Dask distributed, resumable, with every job's result or error
kept (docs/sweeps.md).  The command line is scripts/sweep.py.

A job is an argument list of cheetah-run.  Its result is stored under a key of its arguments and the build's
version (`job_key`): the binary's bytes, the config folder it reads, the commit.  `run_sweep` runs on any Dask
client (a local cluster, or a scheduler with `dask worker` processes on other machines), skips the jobs whose
result is already stored, keeps at most one job per worker thread in flight, retries a failed job once (a
non-zero exit, no JSON, a timeout, a lost worker) and writes one results table per sweep with the provenance of
every row (commit, host, worker, load, wall time).

The job itself (`run_job`) runs on a worker and never raises for a bad run: it returns an attempt record.
Importing this module needs neither Dask nor the library; `run_sweep` and `local_client` import Dask.
"""
import csv
import datetime
import fcntl
import hashlib
import itertools
import json
import os
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time
import uuid

KIND = "cheetah-run"
# cheetah-run's exit status (apps/run/run_main.cpp): 0 the run finished, 3 the robot fell (both are results),
# 1 an error (the JSON then holds "error"), 2 bad usage.
RESULT_EXIT_CODES = (0, 3)
EXIT_MEANING = {1: "error", 2: "bad usage"}
STDERR_TAIL_LINES = 10
# A worker on another machine may keep its checkout elsewhere: this variable names it there (docs/sweeps.md).
ROOT_ENV = "CHEETAH_SWEEP_ROOT"
TABLE_NAME = "results.csv"
MANIFEST_NAME = "sweep.json"


# ------------------------------------------------------------------------------------------------ versions
_hash_cache = {}
_hash_lock = threading.Lock()


def file_sha256(path):
    """The SHA-256 of a file's bytes, cached while its size, mtime and inode stay the same."""
    st = os.stat(path)
    stamp = (st.st_size, st.st_mtime_ns, st.st_ino)
    with _hash_lock:
        hit = _hash_cache.get(path)
    if hit and hit[0] == stamp:
        return hit[1]
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    with _hash_lock:
        _hash_cache[path] = (stamp, h.hexdigest())
    return h.hexdigest()


def tree_sha256(folder):
    """One SHA-256 over every file below a folder: relative names and contents, in sorted order."""
    h = hashlib.sha256()
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames.sort()
        for name in sorted(filenames):
            path = os.path.join(dirpath, name)
            h.update(os.path.relpath(path, folder).encode() + b"\0" + file_sha256(path).encode() + b"\n")
    return h.hexdigest()


def config_dir(binary):
    """The config folder the binary reads first (lib/src/config/data_files.h): $CHEETAH_CONFIG_DIR, else
    <bin>/../share/cheetahrpc/config (installed), else <bin>/../../config (build/bin in the source tree); None
    when there is none of them."""
    env = os.environ.get("CHEETAH_CONFIG_DIR")
    base = os.path.dirname(os.path.abspath(binary))
    for d in ([env] if env else []) + [os.path.join(base, "..", "share", "cheetahrpc", "config"),
                                       os.path.join(base, "..", "..", "config")]:
        if os.path.isdir(d):
            return os.path.normpath(d)
    return None


def git_commit(root):
    """(HEAD's full hash or "unknown", whether tracked files have uncommitted changes)."""
    def git(*args):
        return subprocess.run(["git", "-C", root] + list(args), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                              timeout=30, check=True).stdout.decode().strip()
    try:
        return git("rev-parse", "HEAD"), bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.SubprocessError):
        return "unknown", False


def build_version(binary, root):
    """What a result depends on besides its arguments: the binary's bytes, its config folder's files, the
    commit of the checkout (and whether it had uncommitted changes, which the two hashes cover)."""
    cfg = config_dir(binary)
    commit, dirty = git_commit(root)
    return {"binary_sha256": file_sha256(binary), "config_sha256": tree_sha256(cfg) if cfg else "none",
            "commit": commit, "dirty": dirty}


def job_args(args):
    """A job's argument list as it is run and keyed: strings, with --json added when missing."""
    args = [str(a) for a in args]
    return args if "--json" in args else args + ["--json"]


def input_files(args, root):
    """{argument: SHA-256} for every argument that names an existing .yaml file (relative to root): the inputs
    cheetah-run reads besides its config folder (--robot, --scenario, --controller given as paths)."""
    out = {}
    for a in args:
        if a.endswith(".yaml"):
            path = a if os.path.isabs(a) else os.path.join(root, a)
            if os.path.isfile(path):
                out[a] = file_sha256(path)
    return out


def job_key(args, version, root):
    """The key a job's result is stored under: SHA-256 of the job kind, the argument list, the contents of its
    .yaml arguments, the binary's and the config folder's hashes and the commit."""
    doc = {"kind": KIND, "args": job_args(args), "inputs": input_files(job_args(args), root),
           "binary_sha256": version["binary_sha256"], "config_sha256": version["config_sha256"],
           "commit": version["commit"]}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


# ------------------------------------------------------------------------------------------------ one job
def _utc_now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


def _worker_identity():
    """(address, name) of the Dask worker running this thread; (None, None) outside a worker."""
    try:
        from distributed import get_worker
        w = get_worker()
        return w.address, str(w.name)
    except (ImportError, ValueError):
        return None, None


def parse_metrics(stdout):
    """The JSON object on the last non-empty line of stdout, or None."""
    lines = [l for l in stdout.splitlines() if l.strip()]
    if not lines:
        return None
    try:
        d = json.loads(lines[-1])
    except ValueError:
        return None
    return d if isinstance(d, dict) else None


def _local_paths(spec):
    """(binary, root) on this machine: the client's, or under $CHEETAH_SWEEP_ROOT when that is set."""
    root = os.environ.get(ROOT_ENV) or spec["root"]
    rel = spec["binary_rel"]
    return (os.path.join(root, rel) if rel else spec["binary"]), root


def _version_problem(binary, version):
    """Why this machine's build is not the sweep's (a message), or None."""
    if not os.path.isfile(binary):
        return f"no binary {binary} on this machine"
    sha = file_sha256(binary)
    if sha != version["binary_sha256"]:
        return f"{binary} on this machine differs from the sweep's binary (sha256 {sha[:12]}, not " \
               f"{version['binary_sha256'][:12]}): every worker needs the same build"
    cfg = config_dir(binary)
    cfg_sha = tree_sha256(cfg) if cfg else "none"
    if cfg_sha != version["config_sha256"]:
        return f"the config folder {cfg} on this machine differs from the sweep's (sha256 {cfg_sha[:12]}, not " \
               f"{version['config_sha256'][:12]})"
    return None


def run_job(spec, attempt):
    """Runs one job on this machine and returns its attempt record (never raises for a bad run):
    status "done" (exit 0 or 3 with a JSON object and no "error" in it) or "failed" with the error, the exit
    status, the stderr tail, and the provenance: host, worker, pid, load average before and after, wall time."""
    rec = _blank_attempt(attempt)
    rec["worker"], rec["worker_name"] = _worker_identity()
    rec.update(host=socket.gethostname(), pid=os.getpid(), started_utc=_utc_now(), load_1m_start=os.getloadavg()[0])
    t0 = time.monotonic()
    binary, root = _local_paths(spec)
    problem = _version_problem(binary, spec["version"])
    out = err = ""
    if problem:
        rec["error"] = problem
    else:
        try:
            p = subprocess.run([binary] + spec["args"], cwd=root, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, timeout=spec["timeout"])
            rec["rc"], out, err = p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")
        except subprocess.TimeoutExpired as e:
            rec["error"] = f"timed out after {spec['timeout']:g} s (killed)"
            out, err = (e.stdout or b"").decode(errors="replace"), (e.stderr or b"").decode(errors="replace")
        except OSError as e:
            rec["error"] = f"cannot run {binary}: {e}"
    rec["wall_s"] = round(time.monotonic() - t0, 4)
    rec["load_1m_end"] = os.getloadavg()[0]
    rec["stderr_tail"] = err.strip().splitlines()[-STDERR_TAIL_LINES:]
    if rec["error"]:
        return rec
    rc, metrics = rec["rc"], parse_metrics(out)
    if rc in RESULT_EXIT_CODES and metrics is not None and "error" not in metrics:
        rec["status"], rec["metrics"] = "done", metrics
        return rec
    if metrics is not None:
        rec["partial_metrics"] = metrics   # a failed run's JSON: kept in the record, never in the table
    if rc < 0:
        rec["error"] = f"killed by signal {signal.Signals(-rc).name}" if -rc in signal.valid_signals() \
            else f"killed by signal {-rc}"
    elif metrics is not None and "error" in metrics:
        rec["error"] = f"exit status {rc}: {metrics['error']}"
    elif rc not in RESULT_EXIT_CODES:
        rec["error"] = f"exit status {rc} ({EXIT_MEANING.get(rc, 'unexpected')}): {_own_message(err, binary)}"
    else:
        rec["error"] = f"exit status {rc} but no JSON object on the last line of stdout"
    return rec


def _own_message(stderr, binary):
    """The program's own message on stderr (its last line that starts with "NAME:"; a usage text follows it on
    bad usage), else the last line."""
    lines = stderr.strip().splitlines()
    own = [l for l in lines if l.startswith(os.path.basename(binary) + ":")]
    return (own or lines or ["no message on stderr"])[-1]


def probe(spec):
    """Runs on a worker before the sweep: (host, why this machine cannot run the sweep's jobs or None)."""
    binary, _ = _local_paths(spec)
    return socket.gethostname(), _version_problem(binary, spec["version"])


class ClusterError(Exception):
    """The scheduler or a worker cannot run the sweep's jobs (another environment or build); nothing was run."""


def check_cluster(client, spec):
    """Asks the scheduler (one task goes through it) and every connected worker whether they can run the jobs;
    raises ClusterError naming each one that cannot.  A worker that joins later is checked by each job."""
    try:
        client.submit(probe, spec, pure=False).result(timeout=120)
    except Exception as e:  # noqa: BLE001 - whatever stops a task reaching a worker
        raise ClusterError(f"a test task did not run ({type(e).__name__}: {' '.join(str(e).split())[:300]}); the "
                           "scheduler and every worker need this package importable (PYTHONPATH=<checkout>/python, "
                           "docs/sweeps.md)")
    bad = []
    for addr, r in sorted(client.run(probe, spec, on_error="return").items()):
        if isinstance(r, BaseException):
            bad.append(f"{addr}: {type(r).__name__}: {r}")
        elif r[1]:
            bad.append(f"{addr} ({r[0]}): {r[1]}")
    if bad:
        raise ClusterError("workers that cannot run the sweep's jobs:\n  " + "\n  ".join(bad))


def lost_attempt(exc, attempt):
    """The attempt record of a job whose Dask task raised instead of returning: a lost worker (KilledWorker),
    a cancelled task, a worker that cannot import this module."""
    rec = _blank_attempt(attempt)
    last = getattr(exc, "last_worker", None)
    if last is None:
        rec["error"] = f"{type(exc).__name__}: {exc}"
        return rec
    rec["worker"] = getattr(last, "address", str(last))
    name = getattr(last, "name", None)
    rec["worker_name"] = None if name is None else str(name)
    rec["error"] = f"worker {rec['worker']}{'' if name is None else f' ({name})'} died while it held the job"
    return rec


def _blank_attempt(attempt):
    return {"attempt": attempt, "status": "failed", "error": None, "rc": None, "metrics": None, "stderr_tail": [],
            "host": None, "worker": None, "worker_name": None, "pid": None, "started_utc": None,
            "load_1m_start": None, "load_1m_end": None, "wall_s": None}


# ------------------------------------------------------------------------------------------------ the store
class StoreBusyError(Exception):
    """Another process holds the sweep's folder."""


class ResultStore:
    """A folder: jobs/<key>.json holds a job's record (its status, metrics or error, every attempt), written
    whole through a rename, so a killed sweep leaves whole records; the sweep's manifest and table beside."""

    def __init__(self, folder):
        self.folder = folder
        self.jobs_dir = os.path.join(folder, "jobs")
        os.makedirs(self.jobs_dir, exist_ok=True)

    def lock(self):
        """Holds the folder for this process (an open file with an exclusive lock; close it to let go): two
        sweeps writing one folder at once would each take the other's records for its own."""
        f = open(os.path.join(self.folder, ".lock"), "w")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            raise StoreBusyError(f"another sweep is using {self.folder}")
        return f

    def path(self, key):
        return os.path.join(self.jobs_dir, key + ".json")

    def load(self, key):
        try:
            with open(self.path(key)) as f:
                return json.load(f)
        except FileNotFoundError:
            return None
        except ValueError:
            return None  # a torn or foreign file: the job runs again and the file is replaced

    def save(self, record):
        write_json(self.path(record["key"]), record)


def newest_by_args(store_dir):
    """{argument tuple: record} of the newest finished ("done") record of each argument list in a store,
    whatever build it was run with: what a --report-only rerun reports from after a rebuild changed the keys."""
    by_args = {}
    jobs_dir = os.path.join(store_dir, "jobs")
    for name in sorted(os.listdir(jobs_dir)) if os.path.isdir(jobs_dir) else []:
        try:
            with open(os.path.join(jobs_dir, name)) as f:
                rec = json.load(f)
        except (OSError, ValueError):
            continue
        if isinstance(rec, dict) and rec.get("status") == "done":
            k = tuple(rec.get("args", []))
            if k not in by_args or rec.get("finished_utc", "") > by_args[k].get("finished_utc", ""):
                by_args[k] = rec
    return by_args


def write_json(path, doc):
    tmp = f"{path}.{os.getpid()}.{threading.get_ident()}.tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


# ------------------------------------------------------------------------------------------------ the table
PROVENANCE_COLUMNS = ("commit", "dirty", "binary_sha256", "config_sha256", "host", "worker", "worker_name", "pid",
                      "load_1m_start", "load_1m_end", "started_utc", "wall_s")
LEAD_COLUMNS = ("job", "key", "status", "attempts", "args")
TAIL_COLUMNS = ("rc", "error", "earlier_errors", "stderr_tail")


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (dict, list)):
        return json.dumps(v, sort_keys=True)
    return v


def table_rows(records):
    """One row per job, in the sweep's order: what was run, how it ended, its metrics, the provenance of its
    last attempt."""
    metric_cols = []
    for rec in records:
        for k in (rec.get("metrics") or {}):
            if k not in metric_cols:
                metric_cols.append(k)
    header = list(LEAD_COLUMNS) + metric_cols + list(PROVENANCE_COLUMNS) + list(TAIL_COLUMNS)
    rows = []
    for i, rec in enumerate(records):
        last = rec["attempts"][-1] if rec["attempts"] else {}
        row = {"job": i, "key": rec["key"], "status": rec["status"], "attempts": len(rec["attempts"]),
               "args": shlex.join(rec["args"]), "rc": last.get("rc"), "error": rec.get("error"),
               "earlier_errors": " | ".join(a["error"] for a in rec["attempts"][:-1] if a.get("error")),
               "stderr_tail": " | ".join(last.get("stderr_tail") or [])}
        for k in ("commit", "dirty", "binary_sha256", "config_sha256"):
            row[k] = rec["version"].get(k)
        for k in PROVENANCE_COLUMNS[4:]:
            row[k] = last.get(k)
        row.update(rec.get("metrics") or {})
        rows.append({k: _cell(row.get(k)) for k in header})
    return header, rows


def write_table(path, records):
    header, rows = table_rows(records)
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def rebuild_table(out_dir):
    """Writes the table again from the manifest and the stored records; returns its path."""
    with open(os.path.join(out_dir, MANIFEST_NAME)) as f:
        manifest = json.load(f)
    store = ResultStore(out_dir)
    records = [store.load(k) or _pending_record(k, args, manifest["version"])
               for k, args in zip(manifest["keys"], manifest["jobs"])]
    path = os.path.join(out_dir, TABLE_NAME)
    write_table(path, records)
    return path


def _pending_record(key, args, version):
    return {"key": key, "kind": KIND, "args": args, "status": "not run", "metrics": None, "error": None,
            "attempts": [], "version": version}


# ------------------------------------------------------------------------------------------------ jobs files
class JobsFileError(Exception):
    """A bad jobs file; the message names the file and what is wrong."""


GRID_KEYS = {"base", "grid", "jobs"}


def load_jobs(path):
    """The argument lists of a jobs file.  A .yaml/.yml file holds `base` (arguments of every job), `jobs` (a
    list of argument lists) and `grid` ({option: [values]}: every combination, each appended as option value);
    any other file holds one job a line in shell words, `#` starting a comment."""
    if path.endswith((".yaml", ".yml")):
        import yaml
        try:
            with open(path) as f:
                doc = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError) as e:
            raise JobsFileError(f"{path}: {e}")
        if not isinstance(doc, dict) or set(doc) - GRID_KEYS:
            bad = sorted(set(doc) - GRID_KEYS) if isinstance(doc, dict) else ["(not a mapping)"]
            raise JobsFileError(f"{path}: unknown key {', '.join(map(str, bad))} (known: base, grid, jobs)")
        base = _arg_list(doc.get("base", []), f"{path}: base")
        jobs = [_arg_list(j, f"{path}: jobs[{i}]") for i, j in enumerate(doc.get("jobs") or [[]])]
        grid = doc.get("grid") or {}
        if not isinstance(grid, dict) or any(not isinstance(v, list) or not v for v in grid.values()):
            raise JobsFileError(f"{path}: grid: expected option: [values, ...] entries")
        combos = list(itertools.product(*[[(str(k), _scalar(v, f"{path}: grid.{k}")) for v in vals]
                                          for k, vals in grid.items()]))
        out = [base + j + [a for pair in combo for a in pair] for j in jobs for combo in combos]
    else:
        try:
            with open(path) as f:
                lines = f.read().splitlines()
        except OSError as e:
            raise JobsFileError(f"{path}: {e}")
        out = []
        for n, line in enumerate(lines, 1):
            try:
                words = shlex.split(line, comments=True)
            except ValueError as e:
                raise JobsFileError(f"{path}:{n}: {e}")
            if words:
                out.append(words)
    if not out:
        raise JobsFileError(f"{path}: no jobs")
    return out


def _scalar(v, where):
    if isinstance(v, (dict, list)) or v is None:
        raise JobsFileError(f"{where}: expected a number or a word, got {v!r}")
    return ("true" if v else "false") if isinstance(v, bool) else str(v)


def _arg_list(v, where):
    if not isinstance(v, list):
        raise JobsFileError(f"{where}: expected a list of arguments")
    return [_scalar(a, where) for a in v]


# ------------------------------------------------------------------------------------------------ the sweep
def local_client(jobs):
    """A Dask client on a local cluster of `jobs` threads in this process (each job is a cheetah-run process;
    nothing listens on the network)."""
    import dask
    from distributed import Client, LocalCluster
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):   # read when the scheduler starts
        cluster = LocalCluster(n_workers=1, threads_per_worker=jobs, processes=False, dashboard_address=None)
    return Client(cluster)


def connect(scheduler=None, jobs=1, log=None):
    """A Dask client: on the scheduler at `scheduler` (tcp://HOST:PORT; waits up to 60 s for a worker and
    notes a scheduler that reruns a lost worker's job itself), else on a local cluster of `jobs` threads.
    Raises OSError or TimeoutError when the scheduler cannot be reached or has no worker.  Close it with
    close_client."""
    import logging
    from distributed import Client
    log = log or _say
    logging.getLogger("distributed").setLevel(logging.WARNING)
    if not scheduler:
        return local_client(jobs)
    client = Client(scheduler, timeout="30s")
    try:
        client.wait_for_workers(1, timeout=60)
        af = scheduler_allowed_failures(client)
        if af != 0:
            log(f"sweep: note: the scheduler reruns a lost worker's job itself up to {af} times without "
                "telling the sweep; start it with DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES=0 to have "
                "every lost worker recorded (docs/sweeps.md)")
    except BaseException:
        client.close()
        raise
    return client


def close_client(client):
    """Closes a client of connect() and its local cluster, if it has one."""
    cluster = client.cluster
    client.close()
    if cluster is not None:
        cluster.close()


def _say(msg):
    """Prints a line on stderr above the progress bar."""
    from tqdm import tqdm
    tqdm.write(msg, file=sys.stderr)


def _nthreads(client):
    try:
        return sum(client.nthreads().values())
    except Exception:
        return 0


def run_sweep(jobs, out_dir, binary, client, root=None, timeout=600.0, retries=1, progress=True, log=_say):
    """Runs the jobs (argument lists) not already done in out_dir on the Dask client; returns a summary dict
    {jobs, skipped, executed, done, failed, table}.  A failed attempt is retried `retries` times; every attempt
    is kept in the job's record.  Raises ClusterError (before running anything) when the cluster cannot run the
    jobs, StoreBusyError when another sweep holds out_dir, and whatever the Dask client raises when it fails
    itself (the finished results stay stored: run again to resume)."""
    root = os.path.abspath(root or os.getcwd())
    binary = os.path.abspath(binary)
    if not os.path.isfile(binary):
        raise FileNotFoundError(f"no binary {binary} (build it first: make -j2 all)")
    version = build_version(binary, root)
    store = ResultStore(out_dir)
    lock = store.lock()
    try:
        return _run_locked(jobs, out_dir, store, binary, root, version, client, timeout, retries, progress, log)
    finally:
        lock.close()


def _run_locked(jobs, out_dir, store, binary, root, version, client, timeout, retries, progress, log):
    from distributed import as_completed
    from tqdm import tqdm

    rel = os.path.relpath(binary, root)
    binary_rel = None if rel.startswith("..") else rel
    all_args, keys, seen = [], [], set()
    for args in jobs:
        a = job_args(args)
        k = job_key(a, version, root)
        if k in seen:
            log(f"sweep: the same job twice, run once: {shlex.join(a)}")
            continue
        seen.add(k)
        all_args.append(a)
        keys.append(k)
    write_json(os.path.join(out_dir, MANIFEST_NAME),
               {"kind": KIND, "binary": binary, "root": root, "version": version, "client_host": socket.gethostname(),
                "started_utc": _utc_now(), "timeout_s": timeout, "retries": retries, "jobs": all_args, "keys": keys})

    previous = {k: store.load(k) for k in keys}
    todo = [(k, a) for k, a in zip(keys, all_args) if (previous[k] or {}).get("status") != "done"]
    log(f"sweep: {len(keys)} jobs, {len(keys) - len(todo)} done already, {len(todo)} to run "
        f"(binary {version['binary_sha256'][:12]}, commit {version['commit'][:12]}"
        f"{' with uncommitted changes' if version['dirty'] else ''})")
    if todo and _nthreads(client) > 1 and any("--rpc-latency-ms" not in a and "--rpc-solve-model" not in a
                                              for _, a in todo):
        log("sweep: note: jobs run side by side without --rpc-latency-ms or --rpc-solve-model: their solve "
            "latency follows the machine's load (docs/sweeps.md)")

    base_spec = {"binary": binary, "binary_rel": binary_rel, "root": root, "version": version, "timeout": timeout}
    if todo:
        check_cluster(client, base_spec)

    attempts = {k: [] for k, _ in todo}
    pending = list(reversed(todo))   # popped from the end: the sweep's order
    in_flight = {}
    ac = as_completed()
    counts = {"done": 0, "failed": 0}

    def submit(key, args, attempt):
        spec = dict(base_spec, args=args)
        fut = client.submit(run_job, spec, attempt, key=f"{KIND}-{key[:12]}-{attempt}-{uuid.uuid4().hex[:8]}",
                            pure=False, retries=0)
        in_flight[fut] = (key, args, attempt)
        ac.add(fut)

    def fill():
        # At most one job per worker thread in flight: a lost worker then takes only the jobs it was running.
        slots = max(1, _nthreads(client))
        while pending and len(in_flight) < slots:
            k, a = pending.pop()
            submit(k, a, 1)

    bar = tqdm(total=len(todo), unit="job", desc="sweep", file=sys.stderr, disable=not progress, smoothing=0.1)
    try:
        fill()
        for fut in ac:
            key, args, attempt = in_flight.pop(fut)
            try:
                att = fut.result()
            except Exception as e:  # noqa: BLE001 - a lost worker, a cancelled task: recorded, then retried
                att = lost_attempt(e, attempt)
            fut.release()
            attempts[key].append(att)
            if att["status"] != "done" and attempt <= retries:
                log(f"sweep: retrying ({att['error']}): {shlex.join(args)}")
                submit(key, args, attempt + 1)
                continue
            old = (previous[key] or {}).get("attempts", [])
            store.save({"key": key, "kind": KIND, "args": args, "status": att["status"], "metrics": att["metrics"],
                        "error": att["error"], "attempts": old + attempts[key], "version": version,
                        "finished_utc": _utc_now()})
            counts[att["status"]] += 1
            bar.update(1)
            bar.set_postfix(failed=counts["failed"], refresh=False)
            fill()
    finally:
        bar.close()
        table = rebuild_table(out_dir)
    log(f"sweep: {counts['done']} done, {counts['failed']} failed, {len(keys) - len(todo)} skipped; table {table}")
    return {"jobs": len(keys), "skipped": len(keys) - len(todo), "executed": len(todo), "done": counts["done"],
            "failed": counts["failed"], "table": table}


def scheduler_allowed_failures(client):
    """The scheduler's distributed.scheduler.allowed-failures (how often it reruns a lost worker's task by
    itself, without telling the client), or None when it cannot be asked."""
    try:
        import dask
        return client.run_on_scheduler(dask.config.get, "distributed.scheduler.allowed-failures")
    except Exception:
        return None
