"""Server-less meshcat scenes exported as self-contained static HTML.

meshcat's own ``Visualizer.static_html()`` needs its zmq server running. Here the same
messages are built without a server: each command (``meshcat.commands``) is lowered and packed
with msgpack exactly as the server stores it, and written into the page as a base64 ``fetch`` of
``viewer.handle_command_bytearray``, after the viewer script of the installed meshcat package
(``meshcat/viewer/dist/main.min.js``, ~850 KB, no network). Like the server, the scene keeps one
object, its properties and its last transform per path, so repeated updates do not grow the page.

The viewer script sits in ``<script data-pacman-meshcat-viewer>``; ``share_viewer_script(html,
url)`` swaps it for ``<script data-pacman-meshcat-viewer src=url>`` so a book can ship one copy.
UUIDs are derived from the path, so the same scene gives the same bytes.
"""
from __future__ import annotations

import base64
import hashlib
import html as _html
import re
import uuid as _uuid
from pathlib import Path

import numpy as np

__all__ = ["StaticScene", "viewer_script", "share_viewer_script", "show_html", "VIEWER_MARKER"]

VIEWER_MARKER = "data-pacman-meshcat-viewer"
_VIEWER_RE = re.compile(r"<script " + VIEWER_MARKER + r"(?: src=\"[^\"]*\")?>.*?</script>", re.S)


def viewer_script() -> str:
    """The meshcat viewer JavaScript of the installed package."""
    import meshcat

    p = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    return p.read_text(encoding="utf-8")


def _color(c) -> int:
    if isinstance(c, (int, np.integer)):
        return int(c)
    r, g, b = (int(round(255 * float(x))) for x in list(c)[:3])
    return (r << 16) | (g << 8) | b


def _opacity(c, opacity):
    if opacity is not None:
        return float(opacity)
    if not isinstance(c, (int, np.integer)) and len(c) == 4:
        return float(c[3])
    return 1.0


class StaticScene:
    """Record meshcat commands; ``to_html()`` gives a page that plays them offline.

    Paths are "/"-separated under meshcat's root ``/meshcat`` (e.g. ``"objects/cup"``).
    Geometry helpers place the shape in the node's frame; ``set_transform(path, T)`` moves the
    node. Poses are 4x4 matrices, world z up.
    """

    def __init__(self, background: bool = True, grid: bool = True):
        self._nodes: dict[str, dict] = {}  # path -> {"object": bytes, "props": [bytes], "transform": bytes}
        self._animation: bytes | None = None
        self._sapien: list[tuple[str, object]] = []  # (node path, entity) mirrored
        self._frames: list[dict[str, np.ndarray]] = []
        self._globals: list[bytes] = []
        if not grid:
            self.set_property("/Grid", "visible", False, absolute=True)
        if not background:
            self.set_property("/Background", "visible", False, absolute=True)

    # --- low level ---------------------------------------------------------------------------
    @staticmethod
    def _path(path: str, absolute: bool = False):
        from meshcat.path import Path as MPath

        parts = [p for p in path.split("/") if p]
        return MPath(tuple(parts) if absolute else ("meshcat", *parts))

    @staticmethod
    def _pack(cmd) -> bytes:
        import umsgpack

        return umsgpack.packb(cmd.lower())

    def _uuids(self, path: str, obj) -> None:
        # deterministic ids (meshcat uses uuid1): same scene, same page
        for k, el in (("o", obj), ("g", obj.geometry), ("m", obj.material)):
            el.uuid = str(_uuid.UUID(hashlib.md5(f"{k}:{path}".encode()).hexdigest()))

    def _node(self, key: str) -> dict:
        return self._nodes.setdefault(key, {"object": None, "props": [], "transform": None})

    def set_object(self, path: str, obj) -> None:
        """Set a ``meshcat.geometry.Object`` (mesh, points, lines) at ``path``."""
        from meshcat.commands import SetObject

        self._uuids(path, obj)
        key = "/".join(p for p in path.split("/") if p)
        node = self._node(key)
        node["object"] = self._pack(SetObject(obj, path=self._path(path)))
        node["props"] = []

    def set_transform(self, path: str, T) -> None:
        from meshcat.commands import SetTransform

        T = np.asarray(T, dtype=float)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise ValueError(f"set_transform {path!r}: need a finite 4x4 matrix, got shape {T.shape}")
        key = "/".join(p for p in path.split("/") if p)
        self._node(key)["transform"] = self._pack(SetTransform(T, self._path(path)))

    def set_property(self, path: str, key: str, value, absolute: bool = False) -> None:
        """meshcat ``set_property`` (e.g. ``"visible"``, ``"color"``, ``"opacity"``, ``"position"``).
        ``absolute`` paths address meshcat's own nodes (``/Grid``, ``/Background``, ``/Cameras``)."""
        from meshcat.commands import SetProperty

        msg = self._pack(SetProperty(key, value, self._path(path, absolute)))
        if absolute:
            self._globals.append(msg)
        else:
            self._node("/".join(p for p in path.split("/") if p))["props"].append(msg)

    def delete(self, path: str) -> None:
        key = "/".join(p for p in path.split("/") if p)
        for k in [k for k in self._nodes if k == key or k.startswith(key + "/")]:
            del self._nodes[k]

    def set_camera(self, eye, target=(0.0, 0.0, 0.0)) -> None:
        """Camera position (world, z up) looking at ``target`` (meshcat orbits about its target)."""
        eye = np.asarray(eye, float) - np.asarray(target, float)
        # the camera lives in meshcat's y-up "rotated" frame: (x, y, z)_world -> (x, z, -y)
        self.set_property("/Cameras/default/rotated/<object>", "position",
                          [float(eye[0]), float(eye[2]), float(-eye[1])], absolute=True)
        if np.linalg.norm(target) > 0:
            self.set_transform_abs("/Cameras/default", np.eye(4) + np.pad(
                np.asarray(target, float)[:, None], ((0, 1), (3, 0))))

    def set_transform_abs(self, path: str, T) -> None:
        from meshcat.commands import SetTransform

        self._globals.append(self._pack(SetTransform(np.asarray(T, float), self._path(path, True))))

    # --- geometry ------------------------------------------------------------------------------
    @staticmethod
    def _material(color, opacity=None, wireframe=False):
        from meshcat.geometry import MeshLambertMaterial

        return MeshLambertMaterial(color=_color(color), opacity=_opacity(color, opacity), wireframe=wireframe)

    def add_mesh(self, path: str, vertices, faces, color=(0.7, 0.7, 0.75), opacity=None, T=None,
                 wireframe: bool = False) -> None:
        from meshcat.geometry import Mesh, TriangularMeshGeometry

        v = np.asarray(vertices, dtype=np.float32)
        if not np.isfinite(v).all():
            raise ValueError(f"add_mesh {path!r}: vertices contain NaN or infinite values")
        self.set_object(path, Mesh(TriangularMeshGeometry(v, np.asarray(faces, np.uint32)),
                                   self._material(color, opacity, wireframe)))
        if T is not None:
            self.set_transform(path, T)

    def add_trimesh(self, path: str, mesh, **kw) -> None:
        self.add_mesh(path, mesh.vertices, mesh.faces, **kw)

    def add_box(self, path: str, size, color=(0.6, 0.6, 0.9), opacity=None, T=None) -> None:
        """Box with full side lengths ``size`` centred on the node."""
        from meshcat.geometry import Box, Mesh

        self.set_object(path, Mesh(Box([float(s) for s in size]), self._material(color, opacity)))
        if T is not None:
            self.set_transform(path, T)

    def add_sphere(self, path: str, radius: float, color=(0.9, 0.5, 0.3), opacity=None, T=None) -> None:
        from meshcat.geometry import Mesh, Sphere

        self.set_object(path, Mesh(Sphere(float(radius)), self._material(color, opacity)))
        if T is not None:
            self.set_transform(path, T)

    def add_cylinder(self, path: str, radius: float, length: float, color=(0.5, 0.8, 0.5), opacity=None,
                     T=None, axis: str = "z") -> None:
        """Cylinder along the node's ``axis`` ("x", "y" or "z"), centred."""
        import trimesh

        m = trimesh.creation.cylinder(radius=float(radius), height=float(length), sections=24)
        self.add_mesh(path, _align(m.vertices, axis), m.faces, color=color, opacity=opacity, T=T)

    def add_capsule(self, path: str, radius: float, half_length: float, color=(0.8, 0.7, 0.5), opacity=None,
                    T=None, axis: str = "x") -> None:
        """Capsule of cylinder half-length ``half_length`` along ``axis`` (SAPIEN/PhysX: x)."""
        import trimesh

        m = trimesh.creation.capsule(height=2 * float(half_length), radius=float(radius), count=[12, 12])
        v = m.vertices - [0, 0, half_length]  # trimesh capsules start at z = 0
        self.add_mesh(path, _align(v, axis), m.faces, color=color, opacity=opacity, T=T)

    def add_points(self, path: str, points, colors=None, size: float = 0.003, color=(0.1, 0.4, 0.9)) -> None:
        """Point cloud; ``colors`` (N, 3) in [0, 1] per point, else one ``color``."""
        from meshcat.geometry import PointsGeometry, PointsMaterial, Points

        P = np.asarray(points, dtype=np.float32)
        if colors is None:
            colors = np.tile(np.asarray(color, np.float32)[:3], (len(P), 1))
        C = np.asarray(colors, dtype=np.float32)
        self.set_object(path, Points(PointsGeometry(P.T, C.T), PointsMaterial(size=float(size))))

    def add_frame(self, path: str, T=None, length: float = 0.05) -> None:
        """A triad: x red, y green, z blue."""
        from meshcat.geometry import LineBasicMaterial, LineSegments, PointsGeometry

        pts = np.array([[0, 0, 0], [length, 0, 0], [0, 0, 0], [0, length, 0], [0, 0, 0], [0, 0, length]], np.float32)
        col = np.array([[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1]], np.float32)
        self.set_object(path, LineSegments(PointsGeometry(pts.T, col.T), LineBasicMaterial(vertexColors=True)))
        if T is not None:
            self.set_transform(path, T)

    def add_object(self, path: str, obj, color=(0.75, 0.72, 0.68), T=None, parts: bool = False) -> None:
        """A ``KitchenObject``: its mesh, or (``parts=True``) its collision parts in colours."""
        if parts:
            rng = np.random.default_rng(0)
            for i, p in enumerate(obj.collision_parts()):
                self.add_mesh(f"{path}/part{i:03d}", p.vertices, p.faces, color=tuple(0.35 + 0.6 * rng.random(3)))
        else:
            self.add_mesh(f"{path}/mesh", obj.mesh.vertices, obj.mesh.faces, color=color)
        if T is not None:
            self.set_transform(path, T)

    # --- SAPIEN ------------------------------------------------------------------------------------
    def add_sapien_shapes(self, prefix: str, entity_or_articulation, color=(0.7, 0.7, 0.8)) -> list[str]:
        """Mirror the collision shapes of a SAPIEN entity (actor) or articulation (every link).

        Boxes, spheres, capsules, cylinders and convex/triangle meshes are drawn in each body's
        node; the node poses are set now and recorded by ``record_sapien_frame``. Returns the
        node paths.
        """
        import sapien

        if isinstance(entity_or_articulation, sapien.physx.PhysxArticulation):
            entities = [link.entity for link in entity_or_articulation.get_links()]
        elif isinstance(entity_or_articulation, sapien.Entity):
            entities = [entity_or_articulation]
        else:
            raise TypeError(f"add_sapien_shapes: need a sapien.Entity or PhysxArticulation, got "
                            f"{type(entity_or_articulation).__name__}")
        paths = []
        for k, ent in enumerate(entities):
            body = ent.find_component_by_type(sapien.physx.PhysxRigidBaseComponent)
            if body is None:
                continue
            node = f"{prefix}/{k:02d}_{ent.get_name() or 'body'}"
            for j, shape in enumerate(body.get_collision_shapes()):
                self._add_shape(f"{node}/s{j:02d}", shape, color)
            self._sapien.append((node, ent))
            self.set_transform(node, _pose_matrix(ent.get_pose()))
            paths.append(node)
        return paths

    def _add_shape(self, path: str, shape, color) -> None:
        import sapien

        px = sapien.physx
        T = _pose_matrix(shape.get_local_pose())
        if isinstance(shape, px.PhysxCollisionShapeBox):
            self.add_box(path, 2 * np.asarray(shape.get_half_size()), color=color, T=T)
        elif isinstance(shape, px.PhysxCollisionShapeSphere):
            self.add_sphere(path, shape.get_radius(), color=color, T=T)
        elif isinstance(shape, px.PhysxCollisionShapeCapsule):
            self.add_capsule(path, shape.get_radius(), shape.get_half_length(), color=color, T=T, axis="x")
        elif isinstance(shape, px.PhysxCollisionShapeCylinder):
            self.add_cylinder(path, shape.get_radius(), 2 * shape.get_half_length(), color=color, T=T, axis="x")
        elif isinstance(shape, (px.PhysxCollisionShapeConvexMesh, px.PhysxCollisionShapeTriangleMesh)):
            v = np.asarray(shape.get_vertices()) * np.asarray(shape.get_scale())
            self.add_mesh(path, v, np.asarray(shape.get_triangles()), color=color, T=T)
        # planes (the ground) are not drawn: meshcat shows its own grid

    def record_sapien_frame(self) -> dict[str, np.ndarray]:
        """Append the current poses of all mirrored SAPIEN bodies as one animation frame."""
        frame = {node: _pose_matrix(ent.get_pose()) for node, ent in self._sapien}
        for node, T in frame.items():
            self.set_transform(node, T)
        self._frames.append(frame)
        return frame

    # --- animation ---------------------------------------------------------------------------------
    def animate(self, frames: list[dict[str, np.ndarray]] | None = None, fps: float = 30.0,
                play: bool = True, repetitions: int = 1) -> None:
        """Key-frame animation: ``frames[i]`` maps node paths to 4x4 poses at time i / fps.
        Default: the frames recorded with ``record_sapien_frame``."""
        from meshcat.animation import Animation
        from meshcat.commands import SetAnimation

        frames = self._frames if frames is None else frames
        if not frames:
            raise ValueError("animate: no frames (record some with record_sapien_frame or pass frames)")
        anim = Animation(default_framerate=fps)
        for i, fr in enumerate(frames):
            for path, T in fr.items():
                T = np.asarray(T, dtype=float)
                if not np.isfinite(T).all():
                    raise ValueError(f"animate: frame {i} of {path!r} is not finite")
                with anim.at_frame(_Root(self._path(path)), i) as f:
                    f.set_transform(T)
        self._animation = self._pack(SetAnimation(anim, play=play, repetitions=repetitions))

    # --- export ------------------------------------------------------------------------------------
    def _commands(self) -> list[bytes]:
        out = []
        for node in self._nodes.values():
            if node["object"] is not None:
                out.append(node["object"])
            out += node["props"]
            if node["transform"] is not None:
                out.append(node["transform"])
        out += self._globals
        if self._animation is not None:
            out.append(self._animation)
        return out

    def to_html(self, title: str = "pacman-lab scene") -> str:
        """Self-contained page: the viewer script inline (marked), then the scene's commands."""
        cmds = "".join(
            'fetch("data:application/octet-binary;base64,{}")\n'
            "    .then(res => res.arrayBuffer())\n"
            "    .then(buffer => viewer.handle_command_bytearray(new Uint8Array(buffer)));\n".format(
                base64.b64encode(c).decode("ascii"))
            for c in self._commands()
        )
        return (
            "<!DOCTYPE html>\n<html>\n<head><meta charset=utf-8><title>" + _html.escape(title) + "</title>\n"
            "<style>body {margin: 0;} #meshcat-pane {width: 100vw; height: 100vh; overflow: hidden;}</style>\n"
            "</head>\n<body>\n<div id=\"meshcat-pane\"></div>\n"
            f"<script {VIEWER_MARKER}>\n" + viewer_script() + "\n</script>\n"
            "<script>\nvar viewer = new MeshCat.Viewer(document.getElementById(\"meshcat-pane\"));\n"
            + cmds + "</script>\n</body>\n</html>\n"
        )

    def save(self, path: Path, title: str = "pacman-lab scene") -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.to_html(title), encoding="utf-8")
        return path


class _Root:
    """Minimal stand-in for a Visualizer view (meshcat's Animation.at_frame reads ``.path``)."""

    def __init__(self, path):
        self.path = path


def _align(v: np.ndarray, axis: str) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    if axis == "z":
        return v
    if axis == "x":
        return v[:, [2, 0, 1]]  # z-axis shape -> along x
    if axis == "y":
        return v[:, [1, 2, 0]]
    raise ValueError(f"axis must be 'x', 'y' or 'z', got {axis!r}")


def _pose_matrix(pose) -> np.ndarray:
    from pacman_lab.geometry.poses import sapien_to_matrix

    return sapien_to_matrix(pose)


def share_viewer_script(html: str, script_url: str) -> str:
    """Replace the inline viewer script by ``<script data-pacman-meshcat-viewer src=...>``."""
    if not _VIEWER_RE.search(html):
        raise ValueError("share_viewer_script: no <script data-pacman-meshcat-viewer> in this page")
    tag = f'<script {VIEWER_MARKER} src="{_html.escape(script_url, quote=True)}"></script>'
    return _VIEWER_RE.sub(lambda _m: tag, html, count=1)


def show_html(html: str, height: int = 420):
    """Display a static scene in a notebook (an iframe with ``srcdoc``)."""
    from IPython.display import HTML

    src = html.replace("&", "&amp;").replace('"', "&quot;")
    return HTML(
        f'<div style="height: {int(height)}px; width: 100%; overflow: hidden; resize: both">'
        f'<iframe srcdoc="{src}" style="width: 100%; height: 100%; border: none"></iframe></div>'
    )
