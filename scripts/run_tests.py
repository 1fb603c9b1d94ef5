#!/usr/bin/env python3
"""Runs every test of cheetah-rpc and ends with one line `N passed, N failed[, N skipped]`.

Three kinds of test are counted test by test (not binary by binary):
  * GoogleTest binaries given on the command line (their JSON report is read);
  * pytest files under test/python (a JUnit XML report is read);
  * shell tests test/scripts/*.sh, which print lines `PASS name`, `FAIL name` or `SKIP name: why`.
A binary that crashes or reports nothing counts as one failure under its own name.
"""
import argparse
import glob
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Tally:
    def __init__(self):
        self.passed, self.failed, self.skipped, self.failures = 0, 0, 0, []

    def add(self, name, status):
        if status == "pass":
            self.passed += 1
        elif status == "skip":
            self.skipped += 1
        else:
            self.failed += 1
            self.failures.append(name)


def run_gtest(binary, tally, timeout):
    name = os.path.basename(binary)
    with tempfile.TemporaryDirectory() as td:
        report = os.path.join(td, "r.json")
        t0 = time.time()
        try:
            proc = subprocess.run([binary, f"--gtest_output=json:{report}"], cwd=ROOT,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout)
            out, rc = proc.stdout.decode(errors="replace"), proc.returncode
        except subprocess.TimeoutExpired as e:
            out, rc = (e.stdout or b"").decode(errors="replace") + "\n(timed out)", -1
        dt = time.time() - t0
        counted = 0
        if os.path.exists(report):
            with open(report) as f:
                data = json.load(f)
            for suite in data.get("testsuites", []):
                for case in suite.get("testsuite", []):
                    full = f"{name}:{suite['name']}.{case['name']}"
                    if case.get("result") == "SKIPPED" or case.get("status") == "NOTRUN":
                        tally.add(full, "skip")
                    elif case.get("failures"):
                        tally.add(full, "fail")
                    else:
                        tally.add(full, "pass")
                    counted += 1
        if counted == 0 or (rc != 0 and not any(n.startswith(name + ":") for n in tally.failures)):
            tally.add(f"{name}: exit status {rc}", "fail")
        bad = rc != 0
        print(f"{'FAIL' if bad else 'ok  '} {name} ({counted} tests, {dt:.1f} s)")
        if bad:
            print("\n".join("    " + l for l in out.splitlines()[-60:]))


def run_pytest(tally, timeout):
    files = sorted(glob.glob(os.path.join(ROOT, "test", "python", "test_*.py")))
    if not files:
        return
    with tempfile.TemporaryDirectory() as td:
        report = os.path.join(td, "r.xml")
        t0 = time.time()
        try:
            proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                                   f"--junitxml={report}"] + files, cwd=ROOT,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout)
            out, rc = proc.stdout.decode(errors="replace"), proc.returncode
        except subprocess.TimeoutExpired as e:
            out, rc = (e.stdout or b"").decode(errors="replace") + "\n(timed out)", -1
        counted = 0
        if os.path.exists(report):
            for case in ET.parse(report).getroot().iter("testcase"):
                full = f"pytest:{case.get('classname')}.{case.get('name')}"
                if case.find("skipped") is not None:
                    tally.add(full, "skip")
                elif case.find("failure") is not None or case.find("error") is not None:
                    tally.add(full, "fail")
                else:
                    tally.add(full, "pass")
                counted += 1
        if counted == 0:
            tally.add(f"pytest: exit status {rc}", "fail")
        print(f"{'FAIL' if rc not in (0,) else 'ok  '} pytest ({counted} tests, {time.time() - t0:.1f} s)")
        if rc != 0:
            print("\n".join("    " + l for l in out.splitlines()[-80:]))


def run_scripts(tally, timeout, build):
    for script in sorted(glob.glob(os.path.join(ROOT, "test", "scripts", "*.sh"))):
        name = os.path.basename(script)
        t0 = time.time()
        env = dict(os.environ, BUILD=build)
        try:
            proc = subprocess.run(["bash", script], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, timeout=timeout)
            out, rc = proc.stdout.decode(errors="replace"), proc.returncode
        except subprocess.TimeoutExpired as e:
            out, rc = (e.stdout or b"").decode(errors="replace") + "\n(timed out)", -1
        counted, failed = 0, False
        for line in out.splitlines():
            line = line.strip().replace("\r", "")
            for word, status in (("PASS ", "pass"), ("FAIL ", "fail"), ("SKIP ", "skip")):
                if line.startswith(word):
                    tally.add(f"{name}:{line[len(word):]}", status)
                    counted += 1
                    failed = failed or status == "fail"
        if counted == 0 or rc != 0:
            tally.add(f"{name}: exit status {rc}", "fail")
        bad = rc != 0 or failed
        print(f"{'FAIL' if bad else 'ok  '} {name} ({counted} tests, {time.time() - t0:.1f} s)")
        # A FAIL line is followed by its condition and the log lines the script printed: show them all.
        for line in out.splitlines():
            if line.startswith("SKIP ") or bad:
                print("    " + line)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("binaries", nargs="*")
    a = ap.parse_args()
    # Started in the background by a shell without job control (`nohup make test &`), SIGINT arrives ignored and
    # every test would inherit that: the tests that stop a process with Ctrl-C (run_sim.sh, can_decode.py
    # --live) would then wait for it in vain.  The tests get the default disposition back.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    os.environ.setdefault("PYTHONPATH", "")
    os.environ["PYTHONPATH"] = os.pathsep.join(
        [os.path.join(ROOT, a.build, "lcmtypes", "python"), os.path.join(ROOT, "scripts"), os.environ["PYTHONPATH"]])
    os.environ["CHEETAH_BUILD"] = os.path.join(ROOT, a.build)
    tally = Tally()
    for b in a.binaries:
        run_gtest(os.path.join(ROOT, b) if not os.path.isabs(b) else b, tally, a.timeout)
    run_pytest(tally, a.timeout)
    run_scripts(tally, a.timeout, a.build)
    if tally.failures:
        print("failed:")
        for f in tally.failures:
            print("  " + f)
    line = f"{tally.passed} passed, {tally.failed} failed"
    if tally.skipped:
        line += f", {tally.skipped} skipped"
    print(line)
    sys.exit(1 if tally.failed else 0)


if __name__ == "__main__":
    main()
