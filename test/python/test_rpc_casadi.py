"""The RPC NLP against an independent formulation: scripts/rpc_casadi.py builds the same problem from the
JSON instance rpc-bench writes, with CasADi's own automatic derivatives and its own IPOPT.  On every rpc-bench
instance both must succeed and reach the same optimum (cost within 1e-4 relative, solution within a small
tolerance).  Timing is left to `make bench`."""
import json
import os
import subprocess
import sys

import pytest

ca = pytest.importorskip("casadi")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
BENCH = os.path.join(BUILD, "bin", "rpc-bench")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import rpc_casadi  # noqa: E402


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    if not os.access(BENCH, os.X_OK):
        pytest.skip("%s is not built" % BENCH)
    d = str(tmp_path_factory.mktemp("rpc"))
    subprocess.run([BENCH, "--repeats", "1", "--write-instances", d, "--write-solutions", d], check=True,
                   stdout=subprocess.DEVNULL, cwd=ROOT)
    names = sorted(f[:-len(".json")] for f in os.listdir(d) if f.endswith(".json") and ".solution" not in f)
    out = {}
    for n in names:
        inst = rpc_casadi.load(os.path.join(d, n + ".json"))
        with open(os.path.join(d, n + ".solution.json")) as fh:
            ours = json.load(fh)
        out[n] = (inst, ours, rpc_casadi.solve_instance(inst))
    return out


def test_every_bench_instance_is_there(solved):
    assert set(solved) == {"stand", "trot_in_place", "trot_1mps", "turn_2radps", "lateral_1mps", "bound",
                           "pronk_flight", "pushed_lateral_1p5", "running_trot"}


@pytest.mark.parametrize("name", ["stand", "trot_in_place", "trot_1mps", "turn_2radps", "lateral_1mps", "bound",
                                  "pronk_flight", "pushed_lateral_1p5", "running_trot"])
def test_same_optimum_as_casadi(solved, name):
    inst, ours, cas = solved[name]
    assert ours["status"] == 0, "our IPOPT status %d" % ours["status"]
    assert cas["success"], cas["status"]
    assert rpc_casadi.relative_cost_difference(ours["cost"], cas["cost"]) < 1e-4, (ours["cost"], cas["cost"])
    d = rpc_casadi.solution_difference(inst, ours, cas)
    assert d["x"] < 1e-3, d
    assert d["r"] < 1e-3, d
    assert d["f"] < 1e-3, d


def test_bad_instance_file_is_refused(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"num_legs": 4}')
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "rpc_casadi.py"), str(bad)],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.returncode == 1
    assert "bad.json" in p.stderr and len(p.stderr.strip().splitlines()) == 1
