"""The paper's hand collision check: the SoftHand as 6 boxes against the object's points.

Annex A.2, Sec. III-A: "The hand was approximated using 6 boxes, one for the palm and one for
each of the fingers. In order to detect a collision we check if each one of the points
constituting the point cloud is inside the boxes of the hand."

The boxes describe the open hand (every flex and abduction angle 0) in the SoftHand's palm
frame (+z along the fingers, +x the palm normal, thumb on +y), from the numbers of the SoftHand's public description (CentroEPiaggio/pisa-iit-soft-hand, soft_hand_description/model)
that ``pacman_lab.robots.softhand`` also uses: palm box 36.5 x 91.1 x 84.8 mm centred at
(-3.3, 0, 45.5) mm; each finger a box from its abduction joint along the finger, 14 mm wide
(the finger width) and 25 mm thick (the knuckle, the thickest segment, so the box envelops
every segment), as long as knuckle + phalanges + fingertip + pad sphere (113 mm for the long
fingers, 96.5 mm for the thumb).

Beyond the paper's 6 boxes, ``HandBoxes.softhand(mount=True)`` adds a 7th box around the mount
that our hand carries between the LWR flange and the palm (coupler, clamp and base of CentroEPiaggio/pisa-iit-soft-hand;
``pacman_lab.robots.softhand``). The mount is 66 mm thick against the palm's 36.5 mm, so it
stands ~15 mm proud of the palm surface: with the 6 boxes alone, 504 of 1000 MVBB candidates
judged free started interpenetrating in SAPIEN, nearly all through the mount link (measured on
the paper-scale run, second session).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pacman_lab.geometry.poses import rpy_matrix

from .mvbb import OrientedBox

# Abduction joint origins and rpy in the palm frame (CentroEPiaggio/pisa-iit-soft-hand, soft_hand_description/model, right hand).
_ABD = {
    "thumb": ((0.00567, 0.02962, 0.05531), (0.0, -0.38397, np.pi / 2)),
    "index": ((-0.0033, 0.0195, 0.0937), (np.pi / 2, -1.48353, np.pi / 2)),
    "middle": ((-0.0033, 0.0, 0.1007), (np.pi, -np.pi / 2, 0.0)),
    "ring": ((-0.0033, -0.0195, 0.0937), (-np.pi / 2, -1.51844, -np.pi / 2)),
    "little": ((-0.0033, -0.039, 0.0837), (-np.pi / 2, -1.48353, -np.pi / 2)),
}
PALM_BOX_EXTENTS = (0.0365, 0.0911, 0.0848)  # m
PALM_BOX_CENTRE = (-0.0033, 0.0, 0.0455)  # m, finger axes lie at x = -0.0033
FINGER_WIDTH = 0.014  # m
FINGER_THICKNESS = 0.025  # m, the knuckle (phalanges 18.5, tip 19)
# knuckle-to-inner 17 mm (thumb 22.5), SR pairs 13 + 9 mm, tip 32 mm, pad sphere r 7 mm
LONG_FINGER_LENGTH = 0.017 + 2 * (0.013 + 0.009) + 0.013 + 0.032 + 0.007  # 0.113 m
THUMB_LENGTH = 0.0225 + (0.013 + 0.009) + 0.013 + 0.032 + 0.007  # 0.0965 m
# The mount's collision shapes (coupler r 33 mm h 23 mm; clamp 66 x 72.5 x 25.6 mm; base
# 66 x 66 x 62 mm) span x +-33, y +-36.25, z 0..99 mm in the flange frame; the palm frame sits at
# (2, 6.95, 90.5) mm in it (right hand): one box around all three, in the palm frame.
MOUNT_BOX_EXTENTS = (0.066, 0.0725, 0.099)  # m
MOUNT_BOX_CENTRE = (-0.002, -0.00695, 0.0495 - 0.0905)  # m


@dataclass(frozen=True)
class HandBoxes:
    """The 6 boxes (palm, thumb, index, middle, ring, little) in the palm frame."""

    names: tuple[str, ...]
    boxes: tuple[OrientedBox, ...]

    @classmethod
    def softhand(cls, finger_thickness: float = FINGER_THICKNESS, margin: float = 0.0,
                 mount: bool = False) -> "HandBoxes":
        """The open right SoftHand; ``margin`` [m] inflates every box on each side; ``mount``
        adds a 7th box around the flange mount (see the module docstring)."""
        names, boxes = ["palm"], [OrientedBox(np.array(PALM_BOX_CENTRE), np.eye(3),
                                              np.array(PALM_BOX_EXTENTS) + 2 * margin)]
        for f, (xyz, rpy) in _ABD.items():
            R = rpy_matrix(*rpy)
            length = THUMB_LENGTH if f == "thumb" else LONG_FINGER_LENGTH
            c = np.array(xyz) + R[:, 0] * length / 2
            boxes.append(OrientedBox(c, R, np.array([length, FINGER_WIDTH, finger_thickness]) + 2 * margin))
            names.append(f)
        if mount:
            names.append("mount")
            boxes.append(OrientedBox(np.array(MOUNT_BOX_CENTRE), np.eye(3), np.array(MOUNT_BOX_EXTENTS) + 2 * margin))
        return cls(tuple(names), tuple(boxes))

    def in_frame(self, T: np.ndarray) -> list[OrientedBox]:
        """The boxes placed with the palm pose ``T`` (4x4, palm frame in the object frame)."""
        return [b.transformed(T) for b in self.boxes]

    def collides(self, points: np.ndarray, palm_pose: np.ndarray) -> bool:
        """True when any point lies inside any of the 6 boxes (A.2 Sec. III-A)."""
        return bool(self.colliding_points(points, palm_pose).any())

    def colliding_points(self, points: np.ndarray, palm_pose: np.ndarray) -> np.ndarray:
        """(N,) mask of the points inside any hand box. Vectorised: the points are moved into
        the palm frame once, then each box is an extent test in its own axes."""
        R, d = palm_pose[:3, :3], palm_pose[:3, 3]
        local = (np.asarray(points, float) - d) @ R  # object -> palm frame
        hit = np.zeros(len(local), bool)
        for b in self.boxes:
            q = np.abs((local - b.center) @ b.axes)
            hit |= np.all(q <= b.extents / 2, axis=1)
        return hit

    def collides_many(self, points: np.ndarray, palm_poses: np.ndarray) -> np.ndarray:
        """(M,) collision flags for M palm poses (M, 4, 4) at once (the same test, batched)."""
        P = np.asarray(points, float)
        Ts = np.asarray(palm_poses, float)
        # local[m] = (P - d_m) R_m: (M, N, 3)
        local = np.einsum("nk,mkj->mnj", P, Ts[:, :3, :3]) - np.einsum("mk,mkj->mj", Ts[:, :3, 3], Ts[:, :3, :3])[:, None]
        hit = np.zeros(len(Ts), bool)
        for b in self.boxes:
            q = np.abs((local - b.center) @ b.axes)
            hit |= np.any(np.all(q <= b.extents / 2, axis=2), axis=1)
        return hit

    def bounding_radius(self) -> float:
        return float(max(np.linalg.norm(c) for b in self.boxes for c in b.corners()))


def brute_force_collides(points: np.ndarray, boxes: list[OrientedBox]) -> np.ndarray:
    """Reference check, independent of :meth:`HandBoxes.colliding_points`: a point is inside a
    box when it is on the inner side of all 6 face planes, the planes built from the box's 8
    corners (outward normals by cross products), one point and one plane at a time."""
    out = np.zeros(len(points), bool)
    for b in boxes:
        c = b.corners()  # index = 4 sx + 2 sy + sz with s in {0: -, 1: +}
        centre = c.mean(axis=0)
        faces = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
        planes = []
        for f in faces:
            p0, p1, p2 = c[f[0]], c[f[1]], c[f[3]]
            n = np.cross(p1 - p0, p2 - p0)
            if np.dot(n, centre - p0) > 0:
                n = -n
            planes.append((p0, n / np.linalg.norm(n)))
        for i, x in enumerate(points):
            if out[i]:
                continue
            inside = True
            for p0, n in planes:
                if float(np.dot(x - p0, n)) > 1e-12:
                    inside = False
                    break
            out[i] = inside
    return out
