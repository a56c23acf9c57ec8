"""Drawing a scene (robots, static bodies, frames) into one viser SceneApi, and moving it to new joint values.

Each robot gets one scene node per link frame, nested as its chain is, with its meshes as children, so an update sends
only the poses of the frames that moved. All poses come from app.kinematics; nothing here computes kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import viser
from viser import _messages

from app.collision import world as collision_world
from app.geometry import link_radius, merged_by_frame, primitive_mesh, robot_shapes, robot_size
from app.kinematics import Robot, convert, fk_frames
from app.kinematics.poses import compose_poses, frame_poses
from app.kinematics.transforms import matrix_to_quat
from app.robotfile.scene import Body, Scene
from app.robotfile.xacro_in import is_urdf_source

from .i18n import Translator
from .labels import NAME_ANCHOR, NAME_SCALE, ROW_ANCHOR, Kind, View, group_lines, groups
from .meshes import MeshCache

# Distinct, colour-blind-friendly robot colours (Okabe-Ito), used when a file names none.
PALETTE: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.45, 0.70),
    (0.90, 0.62, 0.0),
    (0.0, 0.62, 0.45),
    (0.80, 0.47, 0.65),
    (0.34, 0.71, 0.91),
    (0.84, 0.37, 0.0),
)
JOINT_GREY = (0.25, 0.25, 0.28)
COLLIDING = (255, 0, 0)  # MoveIt's colour for a link in collision
CONTACT_OPACITY = 0.7  # a URDF link in contact: its collision shapes drawn red over its own meshes


def _rgb(c: tuple[float, float, float]) -> tuple[int, int, int]:
    r, g, b = (round(255 * max(0.0, min(1.0, x))) for x in c)
    return (r, g, b)


def _darker(c: tuple[float, float, float], k: float = 0.6) -> tuple[float, float, float]:
    return (c[0] * k, c[1] * k, c[2] * k)


@dataclass
class Toggles:
    """What the view shows (per tab)."""

    joint_frames: bool = False
    world_frame: bool = True
    grid: bool = True
    tool_frame: bool = True
    dh_frames: bool = False
    collision: bool = False


@dataclass
class RobotNodes:
    robot: Robot
    frames: list[viser.FrameHandle]
    tool: viser.FrameHandle
    labels: list[viser.LabelHandle]
    dh_other: Robot | None = None
    dh_frames: list[viser.FrameHandle] = field(default_factory=list)
    dh_labels: list[viser.LabelHandle] = field(default_factory=list)  # row k's parameters at link frame k + 1
    dh_texts: list[str] = field(default_factory=list)
    other_labels: list[viser.LabelHandle] = field(default_factory=list)  # "S1" … / "M1" … at the other frames
    other_texts: list[str] = field(default_factory=list)
    color: tuple[float, float, float] = (0.5, 0.5, 0.5)
    collision: list[viser.GlbHandle] | None = None  # drawn the first time the View asks for them
    # link frame (fk_frames index; the tool's meshes count as the tip link's) -> its meshes and their own colours
    # (the primitives drawn for a DH robot; a URDF's GLB meshes carry their own materials and are not recoloured)
    meshes: dict[int, list[tuple[viser.MeshHandle, tuple[int, int, int]]]] = field(default_factory=dict)
    # a URDF's meshes are GLB and keep their materials: a link in contact shows its collision shapes in red instead,
    # drawn the first time it touches (frame -> the overlay's meshes)
    contact: dict[int, list[viser.MeshHandle]] = field(default_factory=dict)


def _place(handles: list[viser.FrameHandle], poses: np.ndarray, sent: dict[int, bytes]) -> None:
    """Send each handle its pose (x y z qw qx qy qz) unless it is the one last sent: a slider moves only the frames
    after its joint, and every property set costs a message (and viser's own comparison)."""
    for handle, pose in zip(handles, poses):
        key = pose.tobytes()
        if sent.get(id(handle)) == key:
            continue
        sent[id(handle)] = key
        handle.position = pose[:3]
        handle.wxyz = pose[3:]


def resend_poses(api: viser.SceneApi) -> None:
    """Send the pose of every node of `api` to the browser again, also those viser would skip. After a scene reset the
    browser is left drawing the old node's pose for every name it re-creates: viser's outgoing buffer drops the
    pending remove when a create for the same name follows (they share a redundancy key), its client keeps a node's
    pose across a same-name create, and its setters send nothing for a pose equal to what the new handle holds (the
    identity at creation). So a node whose new pose has a zero position or an identity rotation kept the previous
    robot's. Called at the end of every rebuild, inside its atomic block: the messages replace any pose update still
    queued for the same node, so each node costs two messages."""
    # viser has no public "send this pose even if unchanged"; _queue_scene_message stamps the tab's owner id.
    for name, handle in list(api._handle_from_node_name.items()):
        if handle._impl.removed:
            continue
        wxyz = tuple(float(x) for x in handle.wxyz)
        position = tuple(float(x) for x in handle.position)
        api._queue_scene_message(_messages.SetOrientationMessage(name, (wxyz[0], wxyz[1], wxyz[2], wxyz[3])))
        api._queue_scene_message(_messages.SetPositionMessage(name, (position[0], position[1], position[2])))


def frame_nodes(robot: Robot, base: str) -> list[str]:
    """Scene node names of a robot's base frame, link frames 1..nj and tool frame, drawn under `base`. Link frames nest
    as the chain does and the tool sits under the tip's frame, each placed in its parent (frame_poses(relative=True)),
    so moving one joint re-sends one node and the tool none."""
    node = [f"{base}/f0"]
    for i, j in enumerate(robot.joints):
        node.append(f"{node[j.parent + 1]}/f{i + 1}")
    node.append(f"{node[robot.tip + 1]}/f{len(robot.joints) + 1}")
    return node


def tool_node(robot: Robot, i: int = 0, root: str = "/pendant") -> str:
    """The scene node name of robot i's tool frame."""
    return frame_nodes(robot, f"{root}/r{i}")[-1]


def dh_label(robot: Robot, i: int, tr: Translator) -> str:
    """θ, d, a, α of row i in the robot's file units (display only); the joint variable with its offset, as the
    builder shows it ("θ=q2+90°")."""
    assert robot.dh is not None
    row = robot.dh.rows[i]
    L, A = robot.units.length_scale, robot.units.angle_scale
    lu, au = robot.units.length, "°" if robot.units.angle == "deg" else " rad"
    offset = row.offset / (A if row.kind == "revolute" else L)
    unit = au if row.kind == "revolute" else f" {lu}"
    var = f"q{i + 1}" + (f"{offset:+g}{unit}" if offset else "")
    theta = var if row.kind == "revolute" else f"{row.theta / A:g}{au}"
    d = var if row.kind != "revolute" else f"{row.d / L:g} {lu}"
    return f"{row.name}: θ={theta} d={d} a={row.a / L:g} {lu} α={row.alpha / A:g}{au}"


# Frames closer than this share of robot_size get one label: about a line of text at the first framing.
LABEL_MERGE = 0.03


class SceneView:
    """The drawn scene of one tab. Call `update(qs)` with one q per robot; `set_toggles` to show/hide helpers."""

    def __init__(
        self,
        api: viser.SceneApi,
        scene: Scene,
        tr: Translator,
        toggles: Toggles,
        root: str = "/pendant",
        meshes: MeshCache | None = None,
    ):
        """meshes: the server's cache of encoded URDF meshes (a private one when None)."""
        self.api = api
        self.meshes = meshes if meshes is not None else MeshCache()
        self.root = root
        self.scene = scene
        self.tr = tr
        self.toggles = toggles
        self.robots: list[RobotNodes] = []
        self._sent: dict[int, bytes] = {}  # id(frame handle) -> the pose last sent
        self._red: frozenset[tuple[int, int]] = frozenset()  # (robot, frame) of the links drawn in contact
        self.camera: View | None = None  # the browser's camera as last reported (labels that would overlap join)
        self._qs: tuple[np.ndarray, ...] = ()  # the joint values last drawn
        # the group leader of every DH label of the scene (SceneView._merge_labels's order) as last drawn
        self.label_groups: tuple[int, ...] | None = None
        # labels other parts of the tab draw (a program's waypoints): (handle, its own text, where it is [m])
        self.marks: list[tuple[viser.LabelHandle, str, np.ndarray]] = []
        size = max((robot_size(r.robot) for r in scene.robots), default=1.0)
        self.size = size
        up = np.asarray(scene.up, dtype=float)
        up3 = (float(up[0]), float(up[1]), float(up[2]))
        api.set_up_direction(up3)
        # sky light from the scene's up, a dim floor below: the sides of a link stay readable without an environment
        # map (server.py turns it off); intensity 3 matches the default map's brightness on the seed robots
        api.add_light_hemisphere(
            f"{root}/light",
            sky_color=(255, 255, 255),
            ground_color=(110, 110, 120),
            intensity=3.0,
            position=up3,
        )
        self.world = api.add_frame(f"{root}/world", axes_length=0.15 * size, axes_radius=0.006 * size)
        # the floor lies across the scene's up (a Z-down walker's too) under the lowest frame, so legs hang above it
        self.grid = api.add_grid(
            f"{root}/grid",
            width=2 * size,
            height=2 * size,
            cell_size=_nice(size / 10),
            section_size=_nice(size / 2),
            plane=_floor_plane(up),
            position=up * floor_level(scene),
        )
        for k, body in enumerate(scene.bodies):
            self._add_body(f"{root}/bodies/{k}", body)
        # in a scene of several robots a DH label says whose it is: the walker's legs have the same joint names
        several = sum(sr.robot.dh is not None for sr in scene.robots) > 1
        for i, sr in enumerate(scene.robots):
            color = sr.robot.color or PALETTE[i % len(PALETTE)]
            self.robots.append(self._add_robot(i, sr.robot, color, f"{sr.name} " if several else ""))
        self.set_toggles(toggles)

    def _add_body(self, name: str, body: Body) -> None:
        opacity = float(body.opacity) if body.opacity < 1 else None
        T = body.T
        if body.kind == "box":
            size = body.size
            self.api.add_box(
                name,
                color=_rgb(body.color),
                dimensions=(float(size[0]), float(size[1]), float(size[2])),
                opacity=opacity,
                position=T[:3, 3],
                wxyz=matrix_to_quat(T),
            )
            return
        if body.kind == "plane":  # an infinite floor, drawn as a thin square under its surface, twice the scene wide
            thick = 0.002 * self.size
            T = T @ np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -thick / 2], [0, 0, 0, 1.0]])
            mesh = primitive_mesh("box", (4 * self.size, 4 * self.size, thick))
            vertices, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
        elif body.kind == "mesh" and body.mesh is not None:
            vertices, faces = body.mesh.vertices, body.mesh.faces
        else:
            mesh = primitive_mesh(body.kind, tuple(float(x) for x in body.size))
            vertices, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
        self.api.add_mesh_simple(
            name,
            vertices=np.asarray(vertices, dtype=np.float32),
            faces=np.asarray(faces, dtype=np.uint32),
            color=_rgb(body.color),
            opacity=opacity,
            position=T[:3, 3],
            wxyz=matrix_to_quat(T),
        )

    def _add_robot(self, i: int, robot: Robot, color: tuple[float, float, float], whose: str = "") -> RobotNodes:
        """Robot i's nodes; whose: the robot's name and a space, put before its DH labels' texts ("" for none)."""
        api, base = self.api, f"{self.root}/r{i}"
        r = link_radius(robot)
        nj = len(robot.joints)
        node = frame_nodes(robot, base)
        frames = [
            api.add_frame(node[k], show_axes=False, axes_length=6 * r, axes_radius=0.3 * r) for k in range(nj + 1)
        ]
        tool = api.add_frame(node[nj + 1], show_axes=True, axes_length=6 * r, axes_radius=0.3 * r)
        colors = {
            "base": JOINT_GREY,
            "joint": _darker(color),
            "rail": JOINT_GREY,
            "slider": _darker(color),
            "link": color,
            "tool": JOINT_GREY,
        }
        meshes: dict[int, list[tuple[viser.MeshHandle, tuple[int, int, int]]]] = {}

        def keep(frame: int, handle: viser.MeshHandle, rgb: tuple[int, int, int]) -> None:
            meshes.setdefault(robot.tip + 1 if frame == nj + 1 else frame, []).append((handle, rgb))

        if is_urdf(robot):
            # a URDF draws its own <visual> meshes, encoded once per server; the kinematic primitives would hide them
            for k, m in enumerate(self.meshes.robot(str(robot.source), color).meshes):
                api.add_glb(f"{node[m.frame]}/urdf{k}", m.glb, position=m.position, wxyz=m.wxyz)
        else:
            for (frame, role), mesh in merged_by_frame(robot_shapes(robot)).items():
                c = _rgb(colors[role])
                h = api.add_mesh_simple(
                    f"{node[frame]}/{role}",
                    vertices=np.asarray(mesh.vertices, dtype=np.float32),
                    faces=np.asarray(mesh.faces, dtype=np.uint32),
                    color=c,
                    flat_shading=False,
                )
                # a rail is drawn in its parent's frame and belongs to that link, as the collision model has it
                keep(frame, h, c)
        names = [j.name for j in robot.joints]
        labels = [api.add_label(f"{node[k + 1]}/label", names[k], visible=False) for k in range(nj)]
        nodes = RobotNodes(robot, frames, tool, labels, color=color, meshes=meshes)
        if robot.dh is not None:
            other_conv = "modified" if robot.dh.convention == "standard" else "standard"
            nodes.dh_other = convert(robot, other_conv)
            short = "S" if other_conv == "standard" else "M"  # frames of the other convention: S1 … or M1 …
            for k in range(nj + 2):
                nodes.dh_frames.append(
                    api.add_frame(
                        f"{base}/dh/{k}",
                        show_axes=True,
                        axes_length=4 * r,
                        axes_radius=0.15 * r,
                        visible=False,
                        origin_color=(255, 0, 255),
                    )
                )
            for k in range(1, nj + 1):
                nodes.other_texts.append(f"{whose}{short}{k}")
                nodes.other_labels.append(
                    api.add_label(
                        f"{base}/dh/{k}/label", nodes.other_texts[-1], font_screen_scale=NAME_SCALE, anchor=NAME_ANCHOR
                    )
                )
            for k in range(nj):
                nodes.dh_texts.append(whose + dh_label(robot, k, self.tr))
                nodes.dh_labels.append(
                    api.add_label(f"{node[k + 1]}/dh", nodes.dh_texts[k], visible=False, anchor=ROW_ANCHOR)
                )
        return nodes

    def _show_collision(self, i: int, n: RobotNodes, visible: bool) -> None:
        """Show or hide robot i's <collision> geometry (translucent), drawing it the first time it is shown."""
        if n.collision is None:
            if not visible or not is_urdf(n.robot):
                return
            node = frame_nodes(n.robot, f"{self.root}/r{i}")
            drawn = self.meshes.robot(str(n.robot.source), n.color, collision=True)
            n.collision = [
                self.api.add_glb(f"{node[m.frame]}/collision{k}", m.glb, position=m.position, wxyz=m.wxyz)
                for k, m in enumerate(drawn.meshes)
            ]
        for h in n.collision:
            h.visible = visible

    def set_toggles(self, toggles: Toggles) -> None:
        self.toggles = toggles
        self.world.visible = toggles.world_frame
        self.grid.visible = toggles.grid
        for i, n in enumerate(self.robots):
            self._show_collision(i, n, toggles.collision)
            for f in n.frames[1:]:
                f.show_axes = toggles.joint_frames or toggles.dh_frames
            for lab in n.labels:
                lab.visible = toggles.joint_frames and not toggles.dh_frames
            n.tool.show_axes = toggles.tool_frame
            for f in n.dh_frames:
                f.visible = toggles.dh_frames
            if not toggles.dh_frames:
                for lab in n.dh_labels:
                    lab.visible = False
        if not toggles.dh_frames:
            self.label_groups = None  # drawn again by the next update that shows them
            self._restore_marks()

    def set_marks(self, marks: list[tuple[viser.LabelHandle, np.ndarray]]) -> None:
        """Labels another part of the tab draws, each with where it is (3,) [m]: the DH labels are laid out with them,
        so none covers a waypoint's name ("seed_start" under J3's label). [] forgets them (before they are
        removed)."""
        self._restore_marks()
        self.marks = [(lab, lab.text, np.asarray(p, dtype=np.float64)) for lab, p in marks]
        self.label_groups = None
        if self.toggles.dh_frames and self._qs:
            self._merge_labels(self._others())

    def _restore_marks(self) -> None:
        for lab, text, _ in self.marks:
            if not lab._impl.removed:  # a mark's own text and visibility, as its part drew it
                lab.text, lab.visible = text, True

    def _merge_labels(self, others: list[np.ndarray | None]) -> None:
        """Lay every DH label of the scene out as one set, rows and the other convention's names of every robot:
        labels at one origin, or drawn over each other from the browser's camera, become one label (rows stacked,
        then "M3, M4"). SCARA's J3/J4 and the FANUC's wrist were unreadable, a name could touch a row, and the
        walker's legs' labels touched each other. others: each robot's frame_poses of the other convention
        (nj + 2, 7), None for a robot without a DH table."""
        dh = [(n, q, other) for n, q, other in zip(self.robots, self._qs, others) if other is not None]
        if not dh:
            return
        # rows first, so that a group holding a row is drawn by a row's label; then names, then the marks
        handles = [lab for n, _, _ in dh for lab in n.dh_labels] + [lab for n, _, _ in dh for lab in n.other_labels]
        handles += [lab for lab, _, _ in self.marks]
        texts = [t for n, _, _ in dh for t in n.dh_texts] + [t for n, _, _ in dh for t in n.other_texts]
        texts += [t for _, t, _ in self.marks]
        nj = [len(n.robot.joints) for n, _, _ in dh]
        points = np.concatenate(
            [frame_poses(n.robot, q)[1 : k + 1, :3] for (n, q, _), k in zip(dh, nj)]
            + [other[1 : k + 1, :3] for (_, _, other), k in zip(dh, nj)]
            + [np.reshape([p for _, _, p in self.marks], (-1, 3))]
        )
        kinds: list[Kind] = ["row" for _ in range(sum(nj))]
        kinds += ["name" for _ in range(sum(nj))]
        kinds += ["mark" for _ in self.marks]
        leads = groups(points, texts, kinds, LABEL_MERGE * self.size, self.camera)
        if leads == self.label_groups:
            return
        for k, lab in enumerate(handles):
            if leads[k] == k:
                lab.text = "\n".join(group_lines(texts, kinds, [m for m, g in enumerate(leads) if g == k]))
            lab.visible = leads[k] == k
        self.label_groups = leads

    def _others(self) -> list[np.ndarray | None]:
        """Each robot's frame poses in the other DH convention (nj + 2, 7), None for one without a DH table."""
        return [frame_poses(n.dh_other, q) if n.dh_other is not None else None for n, q in zip(self.robots, self._qs)]

    def set_camera(self, camera: View) -> None:
        """The browser reported its camera: join the DH labels that would now be drawn over each other."""
        self.camera = camera
        if self.toggles.dh_frames and self._qs:
            self._merge_labels(self._others())

    def update(self, qs: tuple[np.ndarray, ...]) -> None:
        """Move every robot to its q (n,) [rad | m]."""
        self._qs = qs
        for n, q in zip(self.robots, qs):
            _place([*n.frames, n.tool], frame_poses(n.robot, q, relative=True), self._sent)
        if self.toggles.dh_frames:
            others = self._others()
            for n, other in zip(self.robots, others):
                if other is not None:
                    _place(n.dh_frames, other, self._sent)
            self._merge_labels(others)

    def mark(self, touching: frozenset[tuple[int, int]]) -> None:
        """Draw the links in `touching` ((robot index, fk_frames index) pairs) red, every other in its own colour (a
        URDF link: a red overlay of its collision shapes, shown while it touches)."""
        if touching == self._red:
            return
        for i, n in enumerate(self.robots):
            if is_urdf(n.robot):
                for frame in sorted({f for r, f in touching ^ self._red if r == i}):
                    red = (i, frame) in touching
                    if frame not in n.contact and red:
                        n.contact[frame] = self._contact_overlay(i, frame)
                    for h in n.contact.get(frame, []):
                        h.visible = red
                continue
            for frame, handles in n.meshes.items():
                red = (i, frame) in touching
                if red != ((i, frame) in self._red):
                    for h, rgb in handles:
                        h.color = COLLIDING if red else rgb
        self._red = touching

    def _contact_overlay(self, i: int, frame: int) -> list[viser.MeshHandle]:
        """Robot i's link `frame` as the collision checker sees it (app.collision's parts: its <collision> shapes, or
        its visuals where it has none), red and translucent, in the link's frame node."""
        node = frame_nodes(self.robots[i].robot, f"{self.root}/r{i}")[frame]
        out: list[viser.MeshHandle] = []
        for part in collision_world(self.scene).parts:
            if part.robot != i or part.frame != frame:
                continue
            for k, shape in enumerate(part.shapes):
                if shape.kind == "mesh" and shape.mesh is not None:
                    vertices, faces = shape.mesh.vertices, shape.mesh.faces
                else:
                    m = primitive_mesh(shape.kind, shape.size)
                    vertices, faces = np.asarray(m.vertices), np.asarray(m.faces)
                out.append(
                    self.api.add_mesh_simple(
                        f"{node}/contact{k}",
                        vertices=np.asarray(vertices, dtype=np.float32),
                        faces=np.asarray(faces, dtype=np.uint32),
                        color=COLLIDING,
                        opacity=CONTACT_OPACITY,
                        position=shape.T[:3, 3],
                        wxyz=matrix_to_quat(shape.T),
                    )
                )
        return out

    def tool_pose(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """(position (3,) [m], wxyz (4,)) in the world of robot i's drawn tool frame: its nodes' poses as last sent,
        composed from the base along the tip's path."""
        n = self.robots[i]
        chain = [n.frames[0], *(n.frames[k + 1] for k in n.robot.tip_path), n.tool]
        pose = compose_poses([[*h.position, *h.wxyz] for h in chain])
        return pose[:3], pose[3:]


def is_urdf(robot: Robot) -> bool:
    """True for a robot read from a URDF file (it is drawn with its own meshes)."""
    return is_urdf_source(robot.source)


def floor_level(scene: Scene) -> float:
    """Where the floor grid lies along the scene's up [m]: at the lowest robot frame (each robot at its start q) or
    body, never above the world origin (a robot on a pedestal keeps its floor at 0)."""
    up = np.asarray(scene.up, dtype=float)
    heights = [0.0]
    for sr in scene.robots:
        heights += [float(h) for h in fk_frames(sr.robot, sr.q)[:, :3, 3] @ up]
    for b in scene.bodies:  # a plane lies through its point; other bodies reach at most half their largest size down
        reach = 0.0 if b.kind == "plane" else 0.5 * float(np.max(np.abs(b.size)))
        heights.append(float(b.T[:3, 3] @ up) - reach)
    return min(heights)


def _floor_plane(up: np.ndarray) -> Literal["xy", "yz", "xz"]:
    """The grid plane across the up axis (scene files allow only the six axis directions)."""
    planes: tuple[Literal["yz"], Literal["xz"], Literal["xy"]] = ("yz", "xz", "xy")
    return planes[int(np.argmax(np.abs(up)))]


def _nice(x: float) -> float:
    """A round grid spacing near x: 1, 2 or 5 times a power of ten."""
    e = np.floor(np.log10(max(x, 1e-6)))
    m = x / 10**e
    return float((1 if m < 1.5 else 2 if m < 3.5 else 5) * 10**e)
