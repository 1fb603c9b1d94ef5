"""The robot as the page draws it: trunk box, leg geometry, and the joint points of each leg from its angles.

The kinematics are those of lib/src/model/kinematics.cpp (leg_link_frames): in a leg's hip frame
  thigh origin = Rx(q0) (0, side l_abad, 0)
  knee         = thigh origin + Rx(q0) Ry(q1) (0, side knee_y_offset, -l_hip)
  foot         = knee + Rx(q0) Ry(q1 + q2) (0, 0, -l_knee)
so the foot equals foot_position_hip(); test/python/test_viewer.py checks it against the library and the
simulator's own foot centres.
"""
import numpy as np

from . import config_files

LEG_NAMES = ("FR", "FL", "BR", "BL")


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


class Robot:
    def __init__(self, name_or_path="mini_cheetah"):
        self.path, doc = config_files.load("robots", name_or_path)
        g = doc["leg_geometry"]
        self.name = doc.get("name", name_or_path)
        self.l_abad, self.l_hip, self.l_knee = float(g["abad_link"]), float(g["hip_link"]), float(g["knee_link"])
        self.knee_y_offset = float(g.get("knee_y_offset", 0.0))
        self.foot_radius = float(g.get("foot_radius", 0.02))
        self.thigh_radius = float(g.get("thigh_radius", 0.02))
        self.shank_radius = float(g.get("shank_radius", 0.012))
        self.trunk_size = [float(v) for v in doc["trunk"]["size"]]
        self.mass = float(doc["lumped"]["mass"])
        self.nominal_height = float(doc["nominal"]["body_height"])
        legs = {leg["name"]: leg for leg in doc["legs"]}
        self.hip_B = np.array([legs[n]["hip_B"] for n in LEG_NAMES], dtype=float)
        self.side = np.array([legs[n]["side"] for n in LEG_NAMES], dtype=float)

    def leg_points_B(self, q):
        """[4 legs][4 points: abad joint, hip joint, knee, foot][3] in the body frame for 12 joint angles."""
        q = np.asarray(q, dtype=float).reshape(4, 3)
        out = np.empty((4, 4, 3))
        for leg in range(4):
            side = self.side[leg]
            r0 = _rx(q[leg, 0])
            r1 = r0 @ _ry(q[leg, 1])
            r2 = r1 @ _ry(q[leg, 2])
            hip = r0 @ np.array([0.0, side * self.l_abad, 0.0])
            knee = hip + r1 @ np.array([0.0, side * self.knee_y_offset, -self.l_hip])
            foot = knee + r2 @ np.array([0.0, 0.0, -self.l_knee])
            out[leg] = self.hip_B[leg] + np.array([np.zeros(3), hip, knee, foot])
        return out

    def description(self):
        """What the page needs to build the robot's meshes (sent once per connection)."""
        return {"name": self.name, "trunk_size": self.trunk_size, "mass": self.mass,
                "nominal_height": self.nominal_height, "foot_radius": self.foot_radius,
                "thigh_radius": self.thigh_radius, "shank_radius": self.shank_radius,
                "legs": list(LEG_NAMES), "hip_B": self.hip_B.tolist()}
