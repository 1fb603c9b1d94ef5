"""The gain tuner (python/cheetahrpc/gains.py) on a made-up evaluator whose optimum and stability bounds are
known, and the score of cheetah-run metrics; no simulation."""
import math
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import gains  # noqa: E402

SHIPPED = gains.load_weights(os.path.join(ROOT, "config", "rpc", "rpc.yaml"))
LABELS = {gains.weight_label(b, j): (b, j) for b in gains.BLOCKS for j in range(3)}
SP = (("forward", 1.0, 0.0, 0.0),)
OPTS = {"seeds": (1,), "factor": 10.0, "max_steps": 3, "max_passes": 4, "min_gain": 0.02, "w_pred": 0.5}


def metrics(track, pred=0.0, fell=False):
    return {"fell": fell, "vx_rmse": track, "vy_rmse": 0.0, "yaw_rate_rmse": 0.0, "prediction_vel_rmse": pred,
            "prediction_yaw_rate_rmse": 0.0}


def made_up(best, falls_above=None, falls_below=None, calls=None):
    """An evaluator: tracking error grows with |log10(w / best[label])| for every weight listed in best; a run
    falls outside (falls_below, falls_above) for Q_thetadot[yaw]."""
    def evaluate(sets):
        if calls is not None:
            calls.append(len(sets))
        out = []
        for w in sets:
            err = 0.1
            for label, opt in best.items():
                b, j = LABELS[label]
                err += 0.05 * abs(math.log10(w[b][j] / opt))
            wz = w["Q_thetadot"][2]
            fell = (falls_above is not None and wz > falls_above) or (falls_below is not None and wz < falls_below)
            out.append([metrics(err, fell=fell)])
        return out
    return evaluate


def test_score_sums_tracking_and_prediction_and_a_fall_is_infinite():
    m = {"fell": False, "vx_rmse": 0.1, "vy_rmse": 0.02, "yaw_rate_rmse": 0.2, "prediction_vel_rmse": 0.08,
         "prediction_yaw_rate_rmse": 0.4}
    s, parts = gains.score([m, m], SP, (1, 2), 0.5)
    assert parts["forward"][0] == pytest.approx(0.1 + 0.02 + gains.L_YAW * 0.2)
    assert parts["forward"][1] == pytest.approx(0.08 + gains.L_YAW * 0.4)
    assert s == pytest.approx(parts["forward"][0] + 0.5 * parts["forward"][1])
    assert math.isinf(gains.score([m, dict(m, fell=True)], SP, (1, 2), 0.5)[0])
    assert math.isinf(gains.score([m, None], SP, (1, 2), 0.5)[0])


def test_tuner_walks_to_the_optimum_and_stops_when_a_pass_moves_nothing():
    best = {"Q_theta[yaw]": 5.0, "R_force[z]": 3.0}  # shipped: 500 and 0.03, i.e. 100x off each way
    t = gains.Tuner(SHIPPED, OPTS, setpoints=SP)
    w = t.run(made_up(best))
    assert w["Q_theta"][2] == pytest.approx(5.0) and w["R_force"][2] == pytest.approx(3.0)
    others = [(b, j) for b, j in gains.tunable(SHIPPED) if (b, j) not in (("Q_theta", 2), ("R_force", 2))]
    assert all(w[b][j] == SHIPPED[b][j] for b, j in others)
    assert t.passes[-1]["moved"] == [] and len(t.passes) == 2   # the second pass confirms
    assert t.passes[0]["moved"] == ["Q_theta[yaw]", "R_force[z]"]
    assert t.passes[0]["score"] == pytest.approx(0.1) and t.passes[0]["weights"][0]["score_from"] > 0.1


def test_stability_bounds_stop_a_direction_and_are_reported():
    # the made-up optimum lies beyond the fall: the tuner stops at the last stable value below it
    t = gains.Tuner(SHIPPED, OPTS, setpoints=SP, only=["Q_thetadot[yaw]"])
    t.run(made_up({"Q_thetadot[yaw]": 50000.0}, falls_above=600.0, falls_below=4.0))
    rec = t.passes[0]["weights"][0]
    assert rec["fell_at"] == {"up": 5000.0, "down": 0.5}
    assert rec["stable_range"] == [5.0, 500.0] and rec["moved"] and rec["to"] == 500.0
    assert t.weights["Q_thetadot"][2] == 500.0 and len(t.passes) == 2


def test_min_gain_keeps_a_weight_when_the_gain_is_too_small():
    t = gains.Tuner(SHIPPED, dict(OPTS, min_gain=0.9), setpoints=SP, only=["Q_theta[yaw]"])
    t.run(made_up({"Q_theta[yaw]": 5.0}))
    assert t.weights == SHIPPED and t.passes[0]["moved"] == []


def test_only_the_named_weights_move_and_each_set_is_evaluated_once():
    calls = []
    t = gains.Tuner(SHIPPED, OPTS, setpoints=SP, only=["Q_p[z]"])
    ev = made_up({"Q_p[z]": 50.0}, calls=calls)
    t.run(ev)
    n = sum(calls)
    assert t.weights["Q_p"][2] == pytest.approx(50.0)
    t2 = gains.Tuner(SHIPPED, OPTS, setpoints=SP, only=["Q_p[z]"])
    t2.cache = dict(t.cache)
    calls2 = []
    t2.run(made_up({"Q_p[z]": 50.0}, calls=calls2))  # a replay from the stored scores: nothing evaluated
    assert sum(calls2) == 0 and t2.weights == t.weights and n > 0


def test_a_falling_start_is_refused():
    t = gains.Tuner(SHIPPED, OPTS, setpoints=SP)
    with pytest.raises(RuntimeError, match="starting weights fall"):
        t.run(made_up({}, falls_above=10.0))


def test_weight_args_round_trip_every_block():
    args = gains.weight_args(SHIPPED)
    assert args.count("--weight") == 6
    got = {a.split("=")[0]: [float(x) for x in a.split("=")[1].split(",")] for a in args[1::2]}
    assert got == SHIPPED
    assert "R_foot[z]" not in [gains.weight_label(b, j) for b, j in gains.tunable(SHIPPED)]  # a zero weight


def test_stability_bounds_find_the_first_fall_each_way():
    ev = made_up({}, falls_above=600.0, falls_below=4.0)   # Q_thetadot[yaw]: shipped 50
    b = gains.stability_bounds(ev, SHIPPED, ["Q_thetadot[yaw]", "Q_p[z]"], factor=10.0, decades=4)
    assert b["Q_thetadot[yaw]"] == {"down": [5.0, 0.5], "up": [500.0, 5000.0]}
    assert b["Q_p[z]"] == {"down": [0.5, None], "up": [5e7, None]}   # never falls; 5e8 is beyond the 1e8 cap
