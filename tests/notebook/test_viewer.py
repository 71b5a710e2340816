"""The meshcat viewer: frame placement, scene objects, closed loops, the server's life cycle."""

import os
import signal
import subprocess
import sys
import textwrap
import time
import urllib.request

import numpy as np
import pytest
import sympy
import umsgpack

import symoro as sm
from symoro.notebook.scene import frame_geometry
from symoro.notebook.viewer import RobotViewer, ViewerError
from symoro.numeric import LoopSolver
from tests.mdh_reference import mdh_matrix, random_robot


def _objects(viewer):
    """path -> the geometry type of each object in the recorded scene."""
    out = {}
    for path in viewer.scene_paths():
        node = viewer.scene.recorder.nodes["/meshcat/" + path]
        data = umsgpack.unpackb(node["object"])["object"]
        out[path] = data["geometries"][0]["type"]
    return out


def _world(viewer, path, q=None):
    """World matrix of a scene node: the product of the transforms along its path."""
    T = np.eye(4)
    parts = ("meshcat/" + path).split("/")
    for k in range(2, len(parts) + 1):  # /meshcat itself only centres the view
        node = viewer.scene.recorder.nodes.get("/" + "/".join(parts[:k]))
        if node is not None and node["transform"] is not None:
            M = np.array(umsgpack.unpackb(node["transform"])["matrix"]).reshape(4, 4).T
            T = T @ M
    return T


def _reference_frames(robot, q):
    """0Tj by the plain MDH product (tests/mdh_reference), frame by frame up the tree."""
    T = {0: np.eye(4)}
    for f in robot.frames:
        value = lambda e: float(e.subs({s: q[s.name] for s in e.free_symbols}))  # noqa: E731
        T[f.j] = T[f.ant] @ mdh_matrix(value(f.gamma), value(f.b), value(f.alpha),
                                       value(f.d), value(f.theta), value(f.r))
    return T


def test_rx90_scene_has_a_triad_and_a_joint_per_frame():
    robot = sm.robots.load("rx90")
    viewer = RobotViewer(robot, sm.robots.values("rx90"))
    objects = _objects(viewer)
    for j in range(robot.nf + 1):
        for axis in "xyz":
            assert objects[f"symoro/frames/{j}/triad/{axis}"] == "CylinderGeometry"
    for j in range(1, robot.nf + 1):
        assert objects[f"symoro/frames/{j}/joint"] == "CylinderGeometry"  # revolute
    assert "symoro/frames/2/link3/seg1" in objects        # d3 = D3 drawn from frame 2
    assert "symoro/frames/3/link4/seg2" in objects        # r4 = RL4 along z4
    assert viewer.joint_names == ("th1", "th2", "th3", "th4", "th5", "th6")


def test_axes_point_along_the_frame_axes_and_joint_along_z():
    robot = sm.robots.load("rx90")
    viewer = RobotViewer(robot, sm.robots.values("rx90"), q={"th2": 0.4, "th3": -0.3})
    T = viewer.frame_transforms()
    for j in (3, 5):
        for column, axis in enumerate("xyz"):
            cylinder = _world(viewer, f"symoro/frames/{j}/triad/{axis}")
            direction = cylinder[:3, 1] / np.linalg.norm(cylinder[:3, 1])  # three.js: y
            assert np.allclose(direction, T[j][:3, column], atol=1e-12), (j, axis)
        joint = _world(viewer, f"symoro/frames/{j}/joint")
        assert np.allclose(joint[:3, 1], T[j][:3, 2], atol=1e-12)  # cylinder along zj
        assert np.allclose(joint[:3, 3], T[j][:3, 3], atol=1e-12)


def test_prismatic_joints_are_boxes_and_their_link_follows_r():
    robot = sm.robots.load("stanford")
    viewer = RobotViewer(robot, sm.robots.values("stanford"), q={"r3": 0.7})
    objects = _objects(viewer)
    assert objects["symoro/frames/3/joint"] == "BoxGeometry"
    assert objects["symoro/frames/1/joint"] == "CylinderGeometry"
    segment = _world(viewer, "symoro/frames/3/rlink/seg")
    T = viewer.frame_transforms()
    # the r segment (unit cylinder scaled by r) runs from O2-side point to O3 along z3
    assert np.isclose(np.linalg.norm(segment[:3, 1]), 0.7)
    assert np.allclose(segment[:3, 3] + segment[:3, 1] / 2, T[3][:3, 3])
    viewer.set_configuration({"r3": 0.2})
    segment = _world(viewer, "symoro/frames/3/rlink/seg")
    assert np.isclose(np.linalg.norm(segment[:3, 1]), 0.2)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_frames_and_link_polylines_match_the_mdh_product(seed):
    rng = np.random.default_rng(seed)
    robot = random_robot(rng, 5, tree=True, offsets=True, prismatic=True, dynamics=False)
    robot = robot.replace(Z=tuple(float(v) for v in mdh_matrix(0.3, 0.2, -0.4, 0.1, 0.5, 0.6)
                                  .ravel()))
    q = {name: float(v) for name, v in zip(
        (s.name for s in robot.joint_variables), rng.uniform(-1, 1, robot.nj), strict=True)}
    viewer = RobotViewer(robot, q=q)
    T = viewer.frame_transforms()
    Z = np.array(robot.Z, dtype=float).reshape(4, 4)
    reference = _reference_frames(robot, q)
    for j in range(robot.nf + 1):
        assert np.allclose(T[j], Z @ reference[j], atol=1e-12)
    # each link polyline is continuous from O_a(j) to O_j, through b then d then r
    for frame in robot.frames:
        segments = sorted(p for p in viewer.scene_paths()
                          if p.startswith(f"symoro/frames/{frame.ant}/link{frame.j}/"))
        if frame.is_prismatic:
            segments.append(f"symoro/frames/{frame.j}/rlink/seg")
        ends = []
        for path in segments:
            W = _world(viewer, path)
            ends.append((W[:3, 3] - W[:3, 1] / 2, W[:3, 3] + W[:3, 1] / 2))
        if not ends:  # all of b, d, r zero: O_j = O_a(j)
            assert np.allclose(T[frame.j][:3, 3], T[frame.ant][:3, 3])
            continue
        assert np.allclose(ends[0][0], T[frame.ant][:3, 3], atol=1e-9)
        for (_, stop), (start, _) in zip(ends, ends[1:], strict=False):  # consecutive pairs
            assert np.allclose(stop, start, atol=1e-9)
        assert np.allclose(ends[-1][1], T[frame.j][:3, 3], atol=1e-9)


def test_sr400_loop_is_drawn_closed_with_the_guide_relations():
    robot = sm.robots.load("sr400")
    viewer = RobotViewer(robot, sm.robots.values("sr400"), q={"th2": 0.3, "th7": -0.2})
    assert viewer.joint_names == ("th1", "th2", "th4", "th5", "th6", "th7")
    T = viewer.frame_transforms()
    assert np.allclose(T[9], T[10], atol=1e-9)  # cut frame 9 and closing frame 10 coincide
    for th2, th7 in [(0.5, 0.1), (-0.4, 0.6), (1.0, -0.3)]:
        viewer.set_configuration({"th2": th2, "th7": th7})
        q = viewer.q
        # guide §1.7/§5.8.1: th3 = pi/2 - th2 + th7, th8 = th2 - th7
        assert q["th3"] == pytest.approx(np.pi / 2 - th2 + th7, abs=1e-9)
        assert q["th8"] == pytest.approx(th2 - th7, abs=1e-9)
        assert viewer.loop_residual < 1e-10
    objects = _objects(viewer)
    assert any(p.startswith("symoro/frames/3/link10/") for p in objects)  # closing link


def test_akr3000_two_loops_close():
    robot = sm.robots.load("akr3000")
    viewer = RobotViewer(robot, sm.robots.values("akr3000"), q={"r5": 0.9, "r6": 0.5})
    assert robot.n_loops == 2 and set(viewer.joint_names) >= {"r5", "r6"}
    assert viewer.loop_residual < 1e-9
    viewer.set_configuration({"r5": 1.0})  # follows the branch it is on
    assert viewer.loop_residual < 1e-9
    T = viewer.frame_transforms()
    for k, kb in robot.loops:
        assert np.allclose(T[k], T[kb], atol=1e-8)
    status = viewer.sliders().children[-1]
    assert "loops closed" in status.value
    viewer.set_configuration({"r5": 0.05, "r6": 0.05})  # actuators too short: cannot close
    assert viewer.loop_residual > 1e-3 and "open" in status.value
    viewer.set_configuration({"r5": 0.9, "r6": 0.5})  # and back
    assert viewer.loop_residual < 1e-9 and "loops closed" in status.value


def test_akr3000_starts_assembled_without_a_configuration():
    """With the actuators at zero the loops cannot close: the viewer finds lengths that do."""
    viewer = RobotViewer(sm.robots.load("akr3000"), sm.robots.values("akr3000"))
    assert viewer.loop_residual < 1e-9 and viewer.solver.method == "closed form"
    assert viewer.q["r5"] > 0 and viewer.q["r6"] > 0
    for step in (0.05, -0.05):  # away from the edge of the assembly region
        viewer.set_configuration({"r5": viewer.q["r5"] + step, "r6": viewer.q["r6"] + step})
        assert viewer.loop_residual < 1e-9


def test_library_and_fallback_solvers_agree():
    robot, values = sm.robots.load("sr400"), sm.robots.values("sr400")
    library = LoopSolver(robot, values)
    own = LoopSolver(robot, values, closed_form=False, newton=False)
    for th2, th7 in [(0.2, -0.3), (0.6, 0.1)]:
        a, b = library.solve({"th2": th2, "th7": th7}), own.solve({"th2": th2, "th7": th7})
        assert library.method == "closed form" and own.method == "least squares"
        for name in ("th3", "th8"):
            assert a[name] == pytest.approx(b[name], abs=1e-9)
        assert np.angle(np.exp(1j * (a["th9"] - b["th9"]))) == pytest.approx(0, abs=1e-9)


def test_missing_numbers_are_named():
    with pytest.raises(ViewerError, match="no numeric value for the length.s. D3, RL4"):
        RobotViewer(sm.robots.load("rx90"))
    fixed = sm.Robot.from_table("fixed", sigma=[0, 2], d=[0, sympy.Symbol("L")])
    with pytest.raises(ViewerError, match="no numeric value for the length.s. L\\."):
        RobotViewer(fixed)
    with pytest.raises(ViewerError, match="^d, frame 2: no numeric value for L"):
        frame_geometry(fixed, {})  # the link polylines name the parameter too


def test_the_viewer_solves_its_loops_with_the_numeric_layer_solver():
    robot, values = sm.robots.load("sr400"), sm.robots.values("sr400")
    viewer = RobotViewer(robot, values, q={"th2": 0.3, "th7": -0.2})
    assert isinstance(viewer.solver, LoopSolver) and viewer.solver.method == "closed form"
    reference = LoopSolver(robot, values).solve({n: viewer.q[n] for n in viewer.joint_names})
    assert viewer.q == reference


def test_a_robot_name_cannot_break_out_of_the_static_page():
    robot = sm.Robot.serial(1, name="</title><script>alert(1)</script>")
    page = RobotViewer(robot).static_html()
    assert "<script>alert(1)" not in page and "&lt;/title&gt;" in page


def test_static_scene_is_self_contained_and_animation_is_stored():
    viewer = RobotViewer(sm.robots.load("planar2r"), sm.robots.values("planar2r"))
    viewer.play(np.column_stack([np.linspace(0, 1, 5), np.linspace(0, -1, 5)]), dt=0.01)
    assert viewer.q["th1"] == pytest.approx(1.0)
    page = viewer.static_html()
    assert "MeshCat.Viewer" in page and "handle_command_bytearray" in page
    assert "127.0.0.1" not in page and "<script src" not in page  # no server, no fetch
    assert viewer.scene.recorder.animation is not None
    animation = umsgpack.unpackb(viewer.scene.recorder.animation)
    assert len(animation["animations"]) >= viewer.robot.nf + 1
    widget = viewer.render_static(height=300)
    assert widget.data.startswith('<div class="symoro-viewer" style="height: 300px;')
    assert widget.data.index("<img") < widget.data.index("<iframe")  # the iframe on top
    # the scene is deterministic: same robot, same page
    again = RobotViewer(sm.robots.load("planar2r"), sm.robots.values("planar2r"))
    again.play(np.column_stack([np.linspace(0, 1, 5), np.linspace(0, -1, 5)]), dt=0.01)
    assert again.static_html() == page


def test_sliders_move_the_scene():
    viewer = RobotViewer(sm.robots.load("rx90"), sm.robots.values("rx90"))
    sliders = viewer.joint_values
    assert [s.description for s in viewer.joint_sliders.values()] == list(viewer.joint_names)
    before = _world(viewer, "symoro/frames/6/joint")
    sliders["th2"].value = 0.8
    assert viewer.q["th2"] == 0.8
    assert not np.allclose(_world(viewer, "symoro/frames/6/joint"), before)
    viewer.set_configuration({"th1": -0.5})
    assert sliders["th1"].value == -0.5
    viewer.set_configuration([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])  # a sequence, in joint order
    assert [s.value for s in sliders.values()] == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    with pytest.raises(ViewerError, match="needs 6 values .th1, th2.*got 2"):
        viewer.set_configuration([0.1, 0.2])


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as stat:  # a zombie is dead too
        return stat.read().split(")")[-1].split()[0] != "Z"


def test_server_starts_serves_and_stops():
    with RobotViewer(sm.robots.load("rx90"), sm.robots.values("rx90")) as viewer:
        url = viewer.url
        pid = viewer.server.pid
        assert url.startswith("http://127.0.0.1:") and _alive(pid)
        with urllib.request.urlopen(url, timeout=10) as page:
            assert b"MeshCat" in page.read()
        viewer.set_configuration({"th1": 0.3})  # commands go through without hanging
        widget = viewer.show(connection="direct")
        assert url in widget.children[0].children[0].value
        assert viewer.running and "live at" in repr(viewer)
    assert not viewer.running and not _alive(pid)
    viewer.close()  # idempotent


def test_server_dies_with_its_kernel():
    """A kernel killed with SIGKILL (as nbval does) leaves no server behind."""
    script = textwrap.dedent("""
        import sys, time
        from symoro.notebook.server import MeshcatServer
        server = MeshcatServer()
        print(server.pid, flush=True)
        time.sleep(60)
    """)
    kernel = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                              text=True)
    try:
        pid = int(kernel.stdout.readline())
        assert _alive(pid)
    finally:
        kernel.send_signal(signal.SIGKILL)
        kernel.wait()
    deadline = time.monotonic() + 10
    while _alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(pid)


def test_without_meshcat_the_viewer_shows_its_picture_and_says_what_to_install():
    """A tutorial's import line works without meshcat (only the 3-D view needs it): a viewer
    cell shows the picture of the frames (matplotlib) and one line naming what to install,
    and raises nothing; starting a live server says what is missing (issue 19, item 4)."""
    import subprocess
    import sys

    code = ("import sys\n"
            "sys.modules['meshcat'] = None  # as if it were not installed\n"
            "from symoro.notebook import ModelMenu, RobotEditor, RobotViewer\n"
            "import symoro as sm\n"
            "robot = sm.robots.load('rx90')\n"
            "RobotEditor(robot), ModelMenu(robot)\n"
            "with RobotViewer(robot, sm.robots.values('rx90'), q={'th2': 0.5}) as viewer:\n"
            "    for shown in (viewer.render_static(height=300), viewer.show()):\n"
            "        print(shown.png.startswith(b'\\x89PNG'),\n"
            "              'needs meshcat' in shown.data,\n"
            "              'data:image/png;base64,' in shown.data)\n"
            "    viewer.play({'th1': [0.0, 0.4]})\n"
            "    print(viewer.q['th1'])\n"
            "    try:\n"
            "        viewer.start()\n"
            "    except Exception as error:\n"
            "        print(type(error).__name__, error)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[:3] == ["True True True", "True True True", "0.4"], lines
    assert lines[3] == ("ViewerError the 3-D view needs meshcat (meshcat is not installed): "
                        "pip install meshcat, or pip install 'symoro[notebook]'")
