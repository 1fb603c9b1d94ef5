"""The Python package python/cheetahrpc over libcheetahrpc.so: installed into a fresh virtual environment,
kinematics against closed-form values and finite differences, RPC solves, `python -m cheetahrpc solve` against
rpc-bench on every instance, errors as exceptions with the API's message, the struct mirrors against the C
headers, the example script, and the controller (lib/include/cheetahrpc/controller.h; those tests fail until
the library implements it)."""
import ctypes
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
LIB_DIR = os.path.join(BUILD, "lib")
RPC_BENCH = os.path.join(BUILD, "bin", "rpc-bench")
MINI = os.path.join(ROOT, "config", "robots", "mini_cheetah.yaml")

os.environ.setdefault("CHEETAHRPC_LIB", os.path.join(LIB_DIR, "libcheetahrpc.so.0"))
sys.path.insert(0, os.path.join(ROOT, "python"))
import cheetahrpc  # noqa: E402
from cheetahrpc import _lib, _types  # noqa: E402


def run(cmd, **kw):
    kw.setdefault("timeout", 600)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="session")
def venv_python(tmp_path_factory):
    """A fresh venv with `pip install ./python` (numpy and the build backend setuptools from PyPI)."""
    d = tmp_path_factory.mktemp("venv")
    rc, out, err = run([sys.executable, "-m", "venv", str(d)])
    assert rc == 0, err
    py = str(d / "bin" / "python")
    env = dict(os.environ, CHEETAHRPC_BUILD_DIR=BUILD, PIP_DISABLE_PIP_VERSION_CHECK="1")
    env.pop("CHEETAHRPC_LIB", None)
    rc, out, err = run([py, "-m", "pip", "install", "-q", os.path.join(ROOT, "python")],
                       env=env, cwd=str(d))
    assert rc == 0, out + err
    return py


def venv_env():
    env = dict(os.environ)
    env.pop("CHEETAHRPC_LIB", None)  # the installed package must find the library by itself
    env.pop("PYTHONPATH", None)
    return env


@pytest.fixture(scope="session")
def instances(tmp_path_factory):
    d = tmp_path_factory.mktemp("instances")
    rc, out, err = run([RPC_BENCH, "--write-instances", str(d)])
    assert rc == 0, err
    files = sorted(str(p) for p in d.glob("*.json"))
    assert len(files) >= 5
    return files


@pytest.fixture
def model():
    with cheetahrpc.Model(MINI) as m:
        yield m


# ---------------------------------------------------------------- installation
def test_venv_install_imports_the_installed_package_and_finds_the_library(venv_python, tmp_path):
    code = ("import json, cheetahrpc, cheetahrpc._build_info as b; "
            "print(json.dumps([cheetahrpc.__file__, cheetahrpc.library_path(), cheetahrpc.library_version(), "
            "b.BUILD_LIB_DIR, cheetahrpc.Model().name]))")
    rc, out, err = run([venv_python, "-c", code], cwd=str(tmp_path), env=venv_env())
    assert rc == 0, err
    pkg, lib, version, recorded, name = json.loads(out)
    assert not pkg.startswith(os.path.join(ROOT, "python")), pkg  # the venv's copy, not the source tree
    assert os.path.realpath(recorded) == os.path.realpath(LIB_DIR)
    assert os.path.realpath(os.path.dirname(lib)) == os.path.realpath(LIB_DIR)
    assert re.fullmatch(r"\d+\.\d+\.\d+", version)
    assert name == "mini_cheetah"  # the default robot file, found from outside the repository


def test_import_loads_nothing_and_a_bad_library_path_is_a_clear_error(tmp_path):
    code = ("import cheetahrpc\n"
            "try:\n    cheetahrpc.Model()\nexcept cheetahrpc.LibraryNotFoundError as e:\n    print('ERR', e)\n")
    env = dict(os.environ, CHEETAHRPC_LIB=str(tmp_path / "nope.so"), PYTHONPATH=os.path.join(ROOT, "python"))
    rc, out, err = run([sys.executable, "-c", code], env=env)
    assert rc == 0, err
    assert out.startswith("ERR") and "nope.so" in out and "CHEETAHRPC_LIB" in out


def test_a_missing_symbol_raises_at_call_time_naming_it():
    lib = _lib.load_library()
    with pytest.raises(cheetahrpc.MissingSymbolError, match="cheetah_no_such_function") as e:
        lib.fn("cheetah_no_such_function")
    assert lib.path in str(e.value)


# ---------------------------------------------------------------- struct layouts
def test_ctypes_mirrors_match_the_c_headers(tmp_path):
    """sizeof and every field offset, as the C compiler sees the installed headers."""
    lines = ["#include <stdio.h>", "#include <stddef.h>", "#include <cheetahrpc.h>",
             "#include <cheetahrpc/controller.h>", "int main(void) {"]
    for cname, cls in _types.C_STRUCTS.items():
        lines.append(f'  printf("{cname} %zu\\n", sizeof(struct {cname}));')
        for field, _ in cls._fields_:
            cf = _types.C_FIELD_NAMES.get((cname, field), field)
            lines.append(f'  printf("{cname}.{field} %zu\\n", offsetof(struct {cname}, {cf}));')
    lines += ["  return 0;", "}"]
    src = tmp_path / "layout.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp_path / "layout"
    rc, out, err = run(["cc", "-std=c99", "-I", os.path.join(ROOT, "lib", "include"), str(src), "-o", str(exe)])
    assert rc == 0, err
    rc, out, err = run([str(exe)])
    assert rc == 0
    c_values = dict(line.rsplit(" ", 1) for line in out.splitlines())
    for cname, cls in _types.C_STRUCTS.items():
        assert int(c_values[cname]) == ctypes.sizeof(cls), cname
        for field, _ in cls._fields_:
            assert int(c_values[f"{cname}.{field}"]) == getattr(cls, field).offset, f"{cname}.{field}"


# ---------------------------------------------------------------- model and kinematics
def test_model_accessors(model):
    assert model.name == "mini_cheetah"
    assert model.num_legs == 4 and model.leg_names == ["FR", "FL", "BR", "BL"]
    assert model.mass == pytest.approx(9.0)
    np.testing.assert_allclose(model.inertia, np.diag([0.07, 0.26, 0.242]), atol=0)
    np.testing.assert_allclose(model.hip_positions, [[0.19, -0.049, 0], [0.19, 0.049, 0], [-0.19, -0.049, 0],
                                                     [-0.19, 0.049, 0]])
    assert model.nominal_height == pytest.approx(0.29)
    np.testing.assert_allclose(model.stand_angles(0), [0.0, -0.8, 1.6])
    lo, hi = model.joint_limits(1)
    assert np.all(lo < hi)
    assert np.all(model.torque_limits(0) > 0)


def closed_form_foot_hip(q, side):
    """Mini Cheetah leg (config: abad 0.062, thigh 0.209, shank 0.195, shank y offset 0.004): the planar leg
    rotated about x by the abad angle."""
    l1, l2, y = 0.209, 0.195, side * (0.062 + 0.004)
    x = -l1 * math.sin(q[1]) - l2 * math.sin(q[1] + q[2])
    z = -l1 * math.cos(q[1]) - l2 * math.cos(q[1] + q[2])
    c, s = math.cos(q[0]), math.sin(q[0])
    return np.array([x, c * y - s * z, s * y + c * z])


def test_foot_position_matches_the_closed_form(model):
    rng = np.random.default_rng(1)
    for leg, side in enumerate([-1, 1, -1, 1]):
        for _ in range(20):
            q = np.array([rng.uniform(-0.4, 0.4), rng.uniform(-1.2, 0.4), rng.uniform(0.6, 2.2)])
            p_hip = model.foot_position_hip(leg, q)
            np.testing.assert_allclose(p_hip, closed_form_foot_hip(q, side), atol=1e-12)
            np.testing.assert_allclose(model.foot_position_body(leg, q), model.hip_position(leg) + p_hip, atol=1e-15)
    # the standing foot of FR (known value from the geometry)
    np.testing.assert_allclose(model.foot_position_body(0, [0, -0.8, 1.6]),
                               [0.19 + 0.014 * math.sin(0.8), -0.115, -0.404 * math.cos(0.8)], atol=1e-12)


def test_jacobian_and_jdot_qdot_match_finite_differences(model):
    rng = np.random.default_rng(2)
    eps = 1e-6
    for leg in range(4):
        q = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-1.0, 0.2), rng.uniform(0.8, 2.0)])
        J = model.foot_jacobian(leg, q)
        for c in range(3):
            dq = np.zeros(3)
            dq[c] = eps
            fd = (model.foot_position_hip(leg, q + dq) - model.foot_position_hip(leg, q - dq)) / (2 * eps)
            np.testing.assert_allclose(J[:, c], fd, atol=1e-8)
        qd = rng.uniform(-5, 5, 3)
        Jdot = (model.foot_jacobian(leg, q + eps * qd) - model.foot_jacobian(leg, q - eps * qd)) / (2 * eps)
        np.testing.assert_allclose(model.foot_jdot_qdot(leg, q, qd), Jdot @ qd, atol=1e-6)


def test_mass_matrix_and_operational_space_inertia(model):
    q = np.array([0.1, -0.7, 1.5])
    for leg in range(4):
        M = model.leg_mass_matrix(leg, q)
        np.testing.assert_allclose(M, M.T, atol=1e-15)
        assert np.all(np.linalg.eigvalsh(M) > 0)
        J = model.foot_jacobian(leg, q)
        np.testing.assert_allclose(model.foot_op_space_inertia(leg, q), np.linalg.inv(J @ np.linalg.solve(M, J.T)),
                                   rtol=1e-9)
    with pytest.raises(cheetahrpc.InvalidArgumentError, match="singular"):
        model.foot_op_space_inertia(0, [0.0, 0.2, 0.0])


def test_inverse_kinematics_round_trip_and_out_of_reach(model):
    rng = np.random.default_rng(3)
    for leg in range(4):
        for _ in range(10):
            q = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-1.0, 0.2), rng.uniform(0.8, 2.0)])
            target = model.foot_position_hip(leg, q)
            q_ik, ok = model.inverse_kinematics(leg, target)
            assert ok
            np.testing.assert_allclose(model.foot_position_hip(leg, q_ik), target, atol=1e-9)
    q_far, ok = model.inverse_kinematics(0, [0.0, 0.0, -2.0])
    assert not ok and abs(q_far[2]) < 1e-12


# ---------------------------------------------------------------- errors
def test_errors_carry_the_api_message(model, tmp_path):
    with pytest.raises(cheetahrpc.FileError, match="no_such_robot.yaml") as e:
        cheetahrpc.Model(str(tmp_path / "no_such_robot.yaml"))
    assert e.value.status == cheetahrpc.errors.ERR_FILE and isinstance(e.value, cheetahrpc.CheetahError)
    bad = tmp_path / "bad_robot.yaml"
    bad.write_text(open(MINI).read().replace("hip_link: 0.209", "hip_link: long"))
    with pytest.raises(cheetahrpc.ParseError, match=r"'leg_geometry\.hip_link'"):
        cheetahrpc.Model(str(bad))
    with pytest.raises(cheetahrpc.NotFiniteError, match=r"q\[1\] is not finite"):
        model.foot_position_body(0, [0.0, float("nan"), 1.6])
    with pytest.raises(cheetahrpc.InvalidArgumentError):
        model.foot_position_body(7, [0.0, -0.8, 1.6])
    with pytest.raises(ValueError, match="q must have 3 elements"):
        model.foot_jacobian(0, [0.0, 1.0])
    model.close()
    with pytest.raises(ValueError, match="closed"):
        model.mass  # noqa: B018


def test_misspelt_gait_is_an_error_naming_it():
    with pytest.raises(cheetahrpc.InvalidArgumentError, match="trott"):
        cheetahrpc.gait_index("trott")
    with pytest.raises(cheetahrpc.InvalidArgumentError, match="trott"):
        cheetahrpc.make_input(gait="trott")
    with cheetahrpc.GaitScheduler() as g:
        with pytest.raises(cheetahrpc.InvalidArgumentError, match="unknown gait 'trott'"):
            g.set("trott")
        assert g.current()[0] == "stand"  # the gait in force is kept


def test_instance_file_errors(tmp_path):
    with pytest.raises(cheetahrpc.FileError, match="missing.json"):
        cheetahrpc.solve_instance_file(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"format":"cheetah-rpc-instance-1","name":"x","num_legs":4}')
    with pytest.raises(cheetahrpc.ParseError, match=r"broken.json: key 'dt': missing"):
        cheetahrpc.solve_instance_file(broken)
    with pytest.raises(cheetahrpc.ParseError, match="not JSON"):
        (tmp_path / "t.json").write_text("{")
        cheetahrpc.load_instance(tmp_path / "t.json")


# ---------------------------------------------------------------- estimator, gait, leg control
def test_estimator_at_rest_stays_at_the_nominal_height():
    with cheetahrpc.Model(MINI) as m:
        q = np.concatenate([m.stand_angles(i) for i in range(4)])
    with cheetahrpc.Estimator(MINI) as est:
        for _ in range(50):
            e = est.update(q=q, tau=np.zeros(12))
        assert e["R_WB"].shape == (3, 3) and e["foot_W"].shape == (4, 3)
        np.testing.assert_allclose(e["quat_WB"], [1, 0, 0, 0], atol=1e-6)
        assert abs(e["p_W"][2] - 0.29) < 0.03
        assert np.all(np.isfinite(est.gyro_bias()))
        with pytest.raises(cheetahrpc.InvalidArgumentError):
            est.update(dt=0.0)
    with pytest.raises(TypeError, match="no field 'kapa_ref'"):
        cheetahrpc.Estimator(MINI, kapa_ref=1.0)
    with pytest.raises(cheetahrpc.InvalidArgumentError):
        cheetahrpc.Estimator(MINI, kappa_ref=-1.0)


def test_gait_table_and_scheduler():
    table = cheetahrpc.gait_table()
    names = [g["name"] for g in table]
    assert names[0] == "stand" and "trot" in names and len(names) == 9
    assert math.isinf(table[0]["period_s"])
    with cheetahrpc.GaitScheduler() as g:
        g.set("trot")
        for _ in range(100):
            g.update(0.001)
        name, period, phase = g.current()
        assert name == "trot" and 0.0 <= phase < 1.0 and math.isfinite(period)
        legs = [g.leg(i) for i in range(4)]
        assert legs[0]["stance"] == legs[3]["stance"] and legs[0]["stance"] != legs[1]["stance"]  # trot pairs
        assert g.contact_at(0, period) == legs[0]["stance"]  # one period ahead: the same


def test_leg_controller_stance_force_is_minus_J_transpose_f(model):
    q = model.stand_angles(0)
    f = np.array([0.0, 0.0, 20.0])
    with cheetahrpc.LegController(MINI) as lc:
        assert lc.num_legs == 4
        c = lc.update_leg(0, "stance", q, np.zeros(3), f_grf_B=f)
        np.testing.assert_allclose(c["tau_ff"], model.foot_jacobian(0, q).T @ (-f), atol=1e-9)
        bad = lc.update_leg(0, "stance", [0, float("nan"), 1.6], np.zeros(3), strict=False)
        assert bad["fault"] and np.all(np.isfinite(bad["tau_ff"]))
        with pytest.raises(cheetahrpc.NotFiniteError):
            lc.update_leg(0, "stance", [0, float("nan"), 1.6], np.zeros(3))
    p, v, a = cheetahrpc.swing_sample([0, 0, 0], [0.1, 0, 0], 0.05, 0.2, 0.5)
    assert p[2] == pytest.approx(0.05) and p[0] == pytest.approx(0.05)


# ---------------------------------------------------------------- RPC
def stand_input(model, **kw):
    feet = model.hip_positions + np.array([0.0, 0.0, 0.0])
    feet[:, 1] += np.array([-0.066, 0.066, -0.066, 0.066])
    feet[:, 2] = 0.0
    return cheetahrpc.make_input(p_foot_W=feet, **kw)


def test_rpc_synchronous_solve_stand(model):
    with cheetahrpc.Rpc(async_=False) as rpc:
        plan = rpc.solve(stand_input(model))
        assert plan.status in (0, 1) or plan.status_name in ("success", "acceptable")
        n = plan.num_segments
        assert n >= 1 and plan.dt.shape == (n,) and plan.states.shape == (n + 1, 12)
        assert plan.footsteps.shape == (n, 4, 3) and plan.forces.shape == (n, 4, 3) and plan.contact.all()
        # standing still: the legs carry the weight and the CoM stays at the height
        fz = plan.forces[:, :, 2].sum(axis=1)
        assert fz.mean() == pytest.approx(model.mass * 9.81, rel=0.05)
        np.testing.assert_allclose(fz, model.mass * 9.81, rtol=0.2)
        np.testing.assert_allclose(plan.com[:, 2], 0.29, atol=0.01)
        assert math.isfinite(plan.cost) and plan.iterations >= 1
        with pytest.raises(cheetahrpc.NotReadyError):
            rpc.request(stand_input(model))  # no solver thread
        with pytest.raises(cheetahrpc.NotFiniteError, match="input.p_W"):
            rpc.solve(stand_input(model, p_W=[0, float("nan"), 0.29]))


def test_rpc_async_request_poll_and_statistics(model):
    with cheetahrpc.Rpc() as rpc:
        assert rpc.poll() == (None, False)
        accepted = False
        for _ in range(100):  # a busy slot is retried next "tick"
            if rpc.request(stand_input(model, t=1.0)):
                accepted = True
                break
            time.sleep(0.001)
        assert accepted
        plan = None
        for _ in range(1000):  # bounded wait for the solver thread, not a timing assertion
            plan, new = rpc.poll()
            if plan is not None:
                break
            time.sleep(0.005)
        assert plan is not None and plan.id >= 1 and plan.t_request == pytest.approx(1.0)
        stats = rpc.statistics()
        assert stats["requests_accepted"] >= 1 and stats["solves"] >= 1 and stats["published"] >= 1
        assert sum(stats["status_counts"].values()) == stats["solves"]


def trot_input(model):
    """A trot at 1 m/s commanded, 0.8 m/s now, turning: every footstep heuristic has something to say."""
    feet = model.hip_positions.copy()
    feet[:, 1] += np.array([-0.066, 0.066, -0.066, 0.066])
    feet[:, 2] = 0.0
    phase = np.array([0.1, 0.6, 0.6, 0.1])
    return cheetahrpc.make_input(p_foot_W=feet, gait="trot", leg_phase=phase, foot_in_contact=phase <= 0.5,
                                 v_des_B=[1.0, 0, 0], v_W=[0.8, 0, 0], yaw_rate_des=0.5)


def test_rpc_heuristics_option(model):
    def footsteps(**kw):
        with cheetahrpc.Rpc(async_=False, **kw) as rpc:
            return rpc.solve(trot_input(model)).footsteps
    by_file = footsteps()
    np.testing.assert_array_equal(footsteps(heuristics="all"), by_file)
    none = footsteps(heuristics="none")
    assert not np.array_equal(none, by_file)
    np.testing.assert_array_equal(footsteps(heuristics=[]), none)
    two = footsteps(heuristics=["capture_point", "translational_stepping"])
    np.testing.assert_array_equal(footsteps(heuristics="translational_stepping,capture_point"), two)
    assert not np.array_equal(two, none) and not np.array_equal(two, by_file)
    with pytest.raises(cheetahrpc.InvalidArgumentError,
                       match=r"options.heuristics: unknown heuristic 'bogus' \(valid: none, all, translational_stepping"):
        cheetahrpc.Rpc(async_=False, heuristics="bogus")


def test_rpc_create_errors_name_the_file(tmp_path):
    with pytest.raises(cheetahrpc.FileError, match="nothing.yaml"):
        cheetahrpc.Rpc(rpc_file=str(tmp_path / "nothing.yaml"))


def test_load_instance_gives_arrays(instances):
    d = cheetahrpc.load_instance(instances[0])
    n = len(d["dt"])
    assert d["contact"].shape == (n, d["num_legs"]) and d["x0"].shape == (12,)


def test_cli_solve_matches_rpc_bench_on_every_instance(venv_python, instances, tmp_path):
    args = [RPC_BENCH, "--json", "--repeats", "3"]
    for f in instances:
        args += ["--instance", f]
    rc, out, err = run(args, cwd=ROOT)
    assert rc == 0, err
    bench = {r["name"]: r for r in json.loads(out)}
    rc, out, err = run([venv_python, "-m", "cheetahrpc", "solve"] + instances, cwd=str(tmp_path), env=venv_env())
    assert rc == 0, err
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == len(instances) == len(bench)
    for r in rows:
        b = bench[r["name"]]
        assert {"status", "iterations", "cost"} <= set(r)
        assert r["iterations"] == b["iterations"], r["name"]
        assert abs(r["cost"] - b["cost"]) <= 1e-9 * abs(b["cost"]), (r["name"], r["cost"], b["cost"])
        raw = r.get("ipopt_status", r["status"] if "status_name" not in r else None)
        if raw is not None:
            assert raw == b["status"], r["name"]


def test_cli_solve_of_a_missing_file_fails_with_the_message(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "python"))
    rc, out, err = run([sys.executable, "-m", "cheetahrpc", "solve", str(tmp_path / "gone.json")], env=env)
    assert rc == 1 and "gone.json" in err and out == ""


def test_example_writes_a_plot(instances, tmp_path):
    png = tmp_path / "plan.png"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.join(ROOT, "python"))
    trot = [f for f in instances if f.endswith("trot_1mps.json")] or instances
    rc, out, err = run([sys.executable, os.path.join(ROOT, "python", "examples", "solve_and_plot.py"), trot[0],
                        "--out", str(png)], env=env)
    assert rc == 0, err
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000


# ---------------------------------------------------------------- controller (controller.h)
# These fail (MissingSymbolError) until the library implements the controller: they are meant to.
@pytest.fixture
def controller():
    with cheetahrpc.Controller(solver_mode="simulated") as c:
        yield c


def stand_sensors(t):
    with cheetahrpc.Model(MINI) as m:
        q = np.concatenate([m.stand_angles(i) for i in range(4)])
    s = cheetahrpc.Controller.default_sensors()
    s.update(t=t, q=q, num_legs=4, imu_valid=1, leg_valid=[1] * 4 + [0] * 4)
    return s


def test_controller_step_with_default_sensors_gives_finite_commands(controller):
    for k in range(20):
        cmd = controller.step(cheetahrpc.Controller.default_sensors(), t=0.001 * (k + 1))
        assert cmd.num_joints == 12
        assert cmd.all_finite() and cmd.q_des.shape == (12,)
    st = controller.status()
    assert st["ticks"] == 20 and st["num_legs"] == 4 and st["mode_name"] in cheetahrpc.controller.MODES
    assert isinstance(st["message"], str) and st["f_W"].shape == (4, 3)


def test_controller_nan_sensors_give_damping_and_are_counted(controller):
    s = stand_sensors(0.001)
    controller.step(s)
    s["t"] = 0.002
    s["q"] = np.array(s["q"])
    s["q"][4] = float("nan")
    cmd = controller.step(s)
    assert cmd.status == cheetahrpc.errors.ERR_NOT_FINITE and cmd.all_finite()
    s["t"] = 0.003
    with pytest.raises(cheetahrpc.NotFiniteError) as e:
        controller.step(s, strict=True)
    assert e.value.commands.all_finite() and str(e.value)
    assert controller.status()["nonfinite_inputs"] >= 2


def test_controller_command_mode_estimate_plan(controller):
    controller.set_command(v_des_B=[0.3, 0.0], gait="trot", mode="stand_up")
    with pytest.raises(cheetahrpc.InvalidArgumentError, match="trott"):
        controller.set_command(gait="trott")
    with pytest.raises(cheetahrpc.NotFiniteError):
        controller.set_command(v_des_B=[float("nan"), 0.0])
    controller.set_mode("stand")
    for k in range(50):
        assert controller.step(stand_sensors(0.001 * (k + 1))).all_finite()
    st = controller.status()
    assert st["mode_name"] in ("stand_up", "stand", "damping")
    e = controller.estimate()
    assert e["R_WB"].shape == (3, 3) and np.all(np.isfinite(e["p_W"]))
    plan = controller.plan()
    assert plan is None or plan.states.shape == (plan.num_segments + 1, 12)
    with pytest.raises(ValueError, match="unknown mode"):
        controller.set_mode("sprint")


def test_controller_heuristics_option():
    for h in ("none", ["height_compensation"], None):
        cheetahrpc.Controller(solver_mode="simulated", heuristics=h).close()
    with pytest.raises(cheetahrpc.InvalidArgumentError, match="listed twice"):
        cheetahrpc.Controller(solver_mode="simulated", heuristics=["capture_point", "capture_point"])


def test_controller_create_errors_and_destroy(tmp_path):
    with pytest.raises(cheetahrpc.FileError, match="no_controller.yaml"):
        cheetahrpc.Controller(controller_file=str(tmp_path / "no_controller.yaml"))
    c = cheetahrpc.Controller(solver_mode="simulated")
    c.close()
    assert c.closed
    c.close()  # twice is fine
    with pytest.raises(ValueError, match="closed"):
        c.step()
