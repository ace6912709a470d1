"""Rigid-body helpers: quaternions (w, x, y, z, SAPIEN's order), SE(3) 4x4 matrices, look-at
frames and random rotations.

The deliverable writes a hand pose relative to an object as T_O^H (A.2 Sec. III): with these
helpers ``T_W_H = compose(T_W_O, T_O_H)`` and ``T_O_H = compose(invert(T_W_O), T_W_H)``.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "quat_to_matrix", "matrix_to_quat", "quat_multiply", "quat_conjugate", "make_pose", "compose",
    "invert", "transform_points", "look_at", "random_rotation", "random_quaternion", "rotation_angle",
    "axis_angle_to_matrix", "pose_to_sapien", "sapien_to_matrix", "rpy_matrix",
]


def quat_to_matrix(q) -> np.ndarray:
    """Rotation matrix of a quaternion (w, x, y, z); normalised first."""
    q = np.asarray(q, dtype=float)
    n = np.linalg.norm(q)
    if not np.isfinite(n) or n < 1e-12:
        raise ValueError(f"quaternion {q} has zero or non-finite norm")
    w, x, y, z = q / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(R) -> np.ndarray:
    """Quaternion (w, x, y, z), w >= 0, of a rotation matrix (Shepperd's method, stable)."""
    R = np.asarray(R, dtype=float)[:3, :3]
    tr = np.trace(R)
    if tr > 0:
        s = 2 * np.sqrt(tr + 1)
        q = np.array([s / 4, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s])
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2 * np.sqrt(max(1 + R[i, i] - R[j, j] - R[k, k], 1e-300))
        q = np.empty(4)
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = s / 4
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def quat_multiply(a, b) -> np.ndarray:
    """Hamilton product a * b (rotation b first, then a)."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
    ])


def quat_conjugate(q) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    return np.array([q[0], -q[1], -q[2], -q[3]])


def make_pose(R=None, p=None) -> np.ndarray:
    """4x4 homogeneous matrix from a rotation (3x3 or quaternion wxyz) and a translation."""
    T = np.eye(4)
    if R is not None:
        R = np.asarray(R, dtype=float)
        T[:3, :3] = quat_to_matrix(R) if R.shape == (4,) else R
    if p is not None:
        T[:3, 3] = p
    return T


def compose(*Ts) -> np.ndarray:
    """T_1 T_2 ... T_n."""
    out = np.eye(4)
    for T in Ts:
        out = out @ np.asarray(T, dtype=float)
    return out


def invert(T) -> np.ndarray:
    """Inverse of a rigid transform (R^T, -R^T p), exact for orthonormal R."""
    T = np.asarray(T, dtype=float)
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def transform_points(T, pts) -> np.ndarray:
    pts = np.asarray(pts, dtype=float)
    return pts @ np.asarray(T)[:3, :3].T + np.asarray(T)[:3, 3]


def axis_angle_to_matrix(axis, angle: float) -> np.ndarray:
    """Rodrigues' formula."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def rotation_angle(R) -> float:
    """Angle (rad) of a rotation matrix, e.g. of R_a^T R_b as an orientation error."""
    c = (np.trace(np.asarray(R)[:3, :3]) - 1) / 2
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def look_at(eye, target, up=(0.0, 0.0, 1.0), forward_axis: str = "z") -> np.ndarray:
    """Pose at ``eye`` whose ``forward_axis`` (``"z"``: camera optical axis, or ``"x"``) points at
    ``target``; the remaining axes are chosen so that "down" of the image is along -up
    (for "z": y points down, x right). Raises if forward is parallel to up."""
    eye, target, up = (np.asarray(v, dtype=float) for v in (eye, target, up))
    f = target - eye
    n = np.linalg.norm(f)
    if n < 1e-12:
        raise ValueError("look_at: eye and target coincide")
    f /= n
    right = np.cross(f, up)
    if np.linalg.norm(right) < 1e-9:
        raise ValueError("look_at: viewing direction is parallel to the up vector")
    right /= np.linalg.norm(right)
    down = np.cross(f, right)
    if forward_axis == "z":
        R = np.stack([right, down, f], axis=1)
    elif forward_axis == "x":
        R = np.stack([f, -right, -down], axis=1)  # x forward, y left, z up
    else:
        raise ValueError(f"forward_axis must be 'z' or 'x', got {forward_axis!r}")
    return make_pose(R, eye)


def random_quaternion(rng: np.random.Generator, n: int | None = None) -> np.ndarray:
    """Uniform random unit quaternion(s) (Shoemake's method), w >= 0."""
    m = 1 if n is None else n
    u1, u2, u3 = rng.random((3, m))
    q = np.stack([
        np.sqrt(u1) * np.cos(2 * np.pi * u3),
        np.sqrt(1 - u1) * np.sin(2 * np.pi * u2),
        np.sqrt(1 - u1) * np.cos(2 * np.pi * u2),
        np.sqrt(u1) * np.sin(2 * np.pi * u3),
    ], axis=1)
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    return q[0] if n is None else q


def random_rotation(rng: np.random.Generator, n: int | None = None) -> np.ndarray:
    """Uniform random rotation matrix (3x3) or an (n, 3, 3) stack."""
    q = random_quaternion(rng, n)
    return quat_to_matrix(q) if n is None else np.stack([quat_to_matrix(x) for x in q])


def pose_to_sapien(T):
    """``sapien.Pose`` of a 4x4 matrix."""
    import sapien

    T = np.asarray(T, dtype=float)
    return sapien.Pose(p=T[:3, 3], q=matrix_to_quat(T[:3, :3]))


def sapien_to_matrix(pose) -> np.ndarray:
    """4x4 matrix of a ``sapien.Pose``."""
    return make_pose(quat_to_matrix(np.asarray(pose.q, dtype=float)), np.asarray(pose.p, dtype=float))


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    """Rotation of URDF roll-pitch-yaw angles (rad): R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])
