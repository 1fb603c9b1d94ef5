#!/usr/bin/env python3
"""A sweep of cheetah-run jobs on Dask distributed (the engine: python/cheetahrpc/sweep.py; docs/sweeps.md).

  sweep.py JOBS --out DIR [--jobs N | --scheduler tcp://HOST:PORT] [--timeout S] [--retries N]
  sweep.py --out DIR --table-only

JOBS is a text file with one cheetah-run argument list a line (shell words, `#` comments) or a .yaml file with
`base`, `jobs` and `grid` (docs/sweeps.md).  Results go to DIR/jobs/<key>.json, the table to DIR/results.csv;
a rerun skips the jobs whose result is stored.  Without --scheduler the jobs run on a local cluster of --jobs
threads (default: the number of cores).  Exit status: 0 when every job is done (a run where the robot fell
is done: it is a result), 1 when a job failed after its retries or the sweep was interrupted, 2 on bad usage.
"""
import argparse
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import sweep  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("jobs_file", nargs="?", metavar="JOBS", help="the jobs file")
    ap.add_argument("--out", required=True, help="the sweep's folder (results store and table)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder (default: build)")
    ap.add_argument("--binary", help="the program to run (default: BUILD/bin/cheetah-run)")
    ap.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:PORT (default: a local cluster)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="local jobs side by side (default: cores)")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds a job may take (default 600)")
    ap.add_argument("--retries", type=int, default=1, help="retries of a failed job (default 1)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument("--table-only", action="store_true", help="rebuild DIR/results.csv from the store; run nothing")
    a = ap.parse_args(argv)
    if a.table_only:
        try:
            print(sweep.rebuild_table(a.out))
        except (OSError, ValueError, KeyError) as e:
            ap.error(f"cannot rebuild the table of {a.out}: {e}")
        return 0
    if not a.jobs_file:
        ap.error("a jobs file is needed (or --table-only)")
    if a.jobs < 1 or a.timeout <= 0 or a.retries < 0:
        ap.error("--jobs must be >= 1, --timeout > 0, --retries >= 0")
    binary = a.binary or os.path.join(a.build, "bin", "cheetah-run")
    if not os.path.isfile(binary):
        ap.error(f"no program {binary} (build it: make -j2 all)")
    try:
        jobs = sweep.load_jobs(a.jobs_file)
    except sweep.JobsFileError as e:
        ap.error(str(e))

    try:
        client = sweep.connect(a.scheduler, a.jobs)
    except (OSError, TimeoutError) as e:
        print(f"sweep: cannot reach the scheduler {a.scheduler} or it has no worker: {e}", file=sys.stderr)
        return 1
    try:
        summary = sweep.run_sweep(jobs, a.out, binary, client, root=ROOT, timeout=a.timeout, retries=a.retries,
                                  progress=not a.no_progress)
    except (sweep.ClusterError, sweep.StoreBusyError) as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"sweep: interrupted; the finished jobs are kept in {a.out}: run again to resume", file=sys.stderr)
        return 1
    except (OSError, TimeoutError) as e:
        print(f"sweep: {type(e).__name__}: {e}; the finished jobs are kept in {a.out}: run again to resume",
              file=sys.stderr)
        return 1
    finally:
        sweep.close_client(client)
    return 0 if summary["failed"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
