#!/usr/bin/env python3
"""Runs the libFuzzer targets built by `make fuzz-build` (test/fuzz/, docs/reliability.md "Fuzzing").

  fuzz.py [--build build-fuzz] [--seconds 60] [--only NAME,...] [--regressions-only] [--json FILE]

For each target: first its committed regression inputs (test/fuzz/regressions/<target>/, each run once), then
fuzzing for --seconds from a working corpus in BUILD/fuzz/corpus/<target>/, seeded with the committed corpus
(test/fuzz/corpus/<target>/) and, for the YAML targets, the files under config/.  A crash, a leak (ASan's leak
check), an undefined-behaviour report, an input running over --timeout seconds or over the memory limit fails
the target; the input that did it is written to BUILD/fuzz/artifacts/<target>/ (commit it as a regression
input once fixed).  Prints a table (corpus size, executions, execs/s) and ends with "N targets ok, N failed".
"""
import argparse
import glob
import json
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FUZZ_DIR = os.path.join(ROOT, "test", "fuzz")

# The YAML targets' seeds: the real files under config/ they load.
CONFIG_SEEDS = {
    "yaml_robot": ["config/robots/*.yaml", "config/experiments/robots/*.yaml"],
    "yaml_controller": ["config/controller/*.yaml"],
    "yaml_heuristics": ["config/heuristics/*.yaml"],
    "yaml_rpc": ["config/rpc/*.yaml"],
    "yaml_scenario": ["config/scenarios/*.yaml", "config/experiments/scenarios/*.yaml"],
    "yaml_operator": ["config/operator/limits.yaml"],
    "operator_script": ["config/operator/demo.yaml", "config/operator/test.yaml"],
}


def targets(build):
    """Target names from the module fragment's list (the one place it is written)."""
    with open(os.path.join(FUZZ_DIR, "module.mk")) as f:
        text = f.read()
    m = re.search(r"^FUZZ_NAMES\s*:=\s*((?:.*\\\n)*.*)$", text, re.M)
    return m.group(1).replace("\\\n", " ").split()


def failure_kind(out):
    for pattern, kind in (("ERROR: LeakSanitizer", "leak"), ("ERROR: AddressSanitizer", "address error"),
                          ("runtime error:", "undefined behaviour"), ("ALARM: working on the last Unit", "timeout"),
                          ("out-of-memory", "out of memory"), ("deadly signal", "crash"), ("fuzz ", "check failed")):
        if pattern in out:
            return kind
    return "exit status"


def final_stats(out):
    stats = {k: int(v) for k, v in re.findall(r"^stat::(\w+):\s+(\d+)", out, re.M)}
    corp = re.findall(r"corp: (\d+)/(\d+)(b|Kb|Mb)", out)
    cov = re.findall(r"\bcov: (\d+)", out)
    if corp:
        n, size, unit = corp[-1]
        stats["corpus_units"] = int(n)
        stats["corpus_bytes"] = int(size) * {"b": 1, "Kb": 1024, "Mb": 1024 * 1024}[unit]
    if cov:
        stats["coverage"] = int(cov[-1])
    return stats


def run_regressions(binary, name, timeout):
    files = sorted(glob.glob(os.path.join(FUZZ_DIR, "regressions", name, "*")))
    if not files:
        return True, 0, ""
    proc = subprocess.run([binary, "-timeout=%d" % timeout] + files, cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, timeout=timeout * len(files) + 60)
    out = proc.stdout.decode(errors="replace")
    return proc.returncode == 0, len(files), out


def seed_work_corpus(name, work):
    os.makedirs(work, exist_ok=True)
    for pattern in CONFIG_SEEDS.get(name, []):
        for path in sorted(glob.glob(os.path.join(ROOT, pattern))):
            dest = os.path.join(work, "config_" + os.path.relpath(path, ROOT).replace("/", "_"))
            if not os.path.exists(dest):
                shutil.copy(path, dest)


def run_target(build, name, seconds, timeout, rss_mb):
    binary = os.path.join(ROOT, build, "fuzz", "fuzz_" + name)
    result = {"target": name}
    if not os.access(binary, os.X_OK):
        result.update(ok=False, kind="not built", detail=binary)
        return result
    ok, n, out = run_regressions(binary, name, timeout)
    result["regressions"] = n
    if not ok:
        result.update(ok=False, kind="regression input: " + failure_kind(out), detail=out[-4000:])
        return result
    if seconds <= 0:
        result["ok"] = True
        return result
    work = os.path.join(ROOT, build, "fuzz", "corpus", name)
    seed_work_corpus(name, work)
    seeds = os.path.join(FUZZ_DIR, "corpus", name)
    artifacts = os.path.join(ROOT, build, "fuzz", "artifacts", name) + "/"
    os.makedirs(artifacts, exist_ok=True)
    cmd = [binary, work] + ([seeds] if os.path.isdir(seeds) else []) + [
        "-max_total_time=%d" % seconds, "-timeout=%d" % timeout, "-rss_limit_mb=%d" % rss_mb,
        "-print_final_stats=1", "-artifact_prefix=" + artifacts, "-max_len=8192"]
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:" + os.environ.get("ASAN_OPTIONS", ""),
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:" + os.environ.get("UBSAN_OPTIONS", ""))
    proc = subprocess.run(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          timeout=seconds + timeout + 120)
    out = proc.stdout.decode(errors="replace")
    result.update(final_stats(out))
    result["seconds"] = seconds
    if proc.returncode != 0:
        saved = re.findall(r"Test unit written to (\S+)", out)
        result.update(ok=False, kind=failure_kind(out), artifact=saved[-1] if saved else None, detail=out[-4000:])
    else:
        result["ok"] = True
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build-fuzz")
    ap.add_argument("--seconds", type=int, default=60, help="fuzzing time per target (0: regression inputs only)")
    ap.add_argument("--only", help="comma-separated target names")
    ap.add_argument("--regressions-only", action="store_true")
    ap.add_argument("--timeout", type=int, default=10, help="seconds one input may take")
    ap.add_argument("--rss-limit-mb", type=int, default=2048)
    ap.add_argument("--json", help="also write the results here")
    a = ap.parse_args()
    names = targets(a.build)
    if a.only:
        wanted = a.only.split(",")
        unknown = [w for w in wanted if w not in names]
        if unknown:
            sys.exit("fuzz.py: unknown target(s) %s (known: %s)" % (", ".join(unknown), ", ".join(names)))
        names = wanted
    seconds = 0 if a.regressions_only else a.seconds
    results = []
    print("%-18s %7s %10s %9s %8s %6s  %s" % ("target", "corpus", "execs", "execs/s", "cov", "regr", "result"))
    for name in names:
        r = run_target(a.build, name, seconds, a.timeout, a.rss_limit_mb)
        results.append(r)
        print("%-18s %7s %10s %9s %8s %6s  %s" % (
            name, r.get("corpus_units", "-"), r.get("number_of_executed_units", "-"),
            r.get("average_exec_per_sec", "-"), r.get("coverage", "-"), r.get("regressions", "-"),
            "ok" if r["ok"] else "FAIL: %s%s" % (r["kind"], " (input: %s)" % r["artifact"] if r.get("artifact") else "")),
            flush=True)
        if not r["ok"]:
            print("\n".join("    " + l for l in r.get("detail", "").splitlines()[-40:]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump([{k: v for k, v in r.items() if k != "detail"} for r in results], f, indent=1)
    bad = [r["target"] for r in results if not r["ok"]]
    print("%d targets ok, %d failed%s" % (len(results) - len(bad), len(bad), (": " + ", ".join(bad)) if bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
