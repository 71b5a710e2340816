"""A URDF robot's visual meshes in the meshcat scene, under the MDH frames (issue 13, item 4)."""

import math
import warnings

import numpy as np
import pytest
import umsgpack

from symoro.io.urdf import origin_matrix
from symoro.io.urdf_mdh import UrdfWarning, read_urdf
from symoro.notebook.scene import ROOT, urdf_visuals
from symoro.notebook.viewer import RobotViewer

# A two-joint arm: a revolute joint about z, then one about y, and a tool welded to the arm.
# The forearm's mesh is placed by a visual <origin> and scaled; the tool is a box.
URDF = """<robot name="meshy">
  <link name="base"/>
  <link name="upper">
    <visual><origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry></visual>
  </link>
  <link name="fore">
    <visual><origin xyz="0.1 0.02 -0.03" rpy="0.3 -0.2 0.5"/>
      <geometry><mesh filename="meshes/cube.stl" scale="0.5 0.25 2"/></geometry>
      <material name="red"><color rgba="1 0 0 0.5"/></material></visual>
  </link>
  <link name="tool">
    <visual><geometry><box size="0.02 0.04 0.06"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.05 0 0.3" rpy="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="fixed"><parent link="fore"/><child link="tool"/>
    <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/></joint>
</robot>
"""


def _cube_stl() -> str:
    """An ASCII STL of the unit cube centred on the origin: 12 triangles."""
    facets = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u, v = (axis + 1) % 3, (axis + 2) % 3
            corners = []
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = np.zeros(3)
                p[axis], p[u], p[v] = 0.5 * sign, 0.5 * a, 0.5 * b
                corners.append(p)
            normal = np.zeros(3)
            normal[axis] = sign
            for tri in ((0, 1, 2), (0, 2, 3)):
                vertices = "".join("      vertex {:g} {:g} {:g}\n".format(*corners[i])
                                   for i in tri)
                facets.append("  facet normal {:g} {:g} {:g}\n    outer loop\n".format(*normal)
                              + vertices + "    endloop\n  endfacet\n")
    return "solid cube\n" + "".join(facets) + "endsolid cube\n"


@pytest.fixture()
def urdf_file(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "cube.stl").write_text(_cube_stl())
    path = tmp_path / "meshy.urdf"
    path.write_text(URDF)
    return path


def _rotation(axis, angle):
    """4 × 4 rotation about a unit axis (Rodrigues), written here independently of symoro."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K
    return T


def _urdf_pose(q1, q2):
    """The forearm link frame in the world, straight from the URDF's joints."""
    upper = origin_matrix((0, 0, 0.4)) @ _rotation((0, 0, 1), q1)
    return upper @ origin_matrix((0.05, 0, 0.3), (0, 0, 0.2)) @ _rotation((0, 1, 0), q2)


def _node(viewer, path):
    return viewer.scene.recorder.nodes[f"/meshcat/{ROOT}/{path}"]


def _matrix(packed):
    return np.array(umsgpack.unpackb(packed)["matrix"], dtype=float).reshape(4, 4).T


def _visible(viewer, frame):
    properties = [umsgpack.unpackb(p) for p in _node(viewer, f"frames/{frame}/visual")
                  ["properties"]]
    assert [p["property"] for p in properties] == ["visible"]  # the last value only
    return properties[0]["value"]


def test_mesh_hangs_under_its_frame_at_the_urdf_pose(urdf_file):
    mapping = read_urdf(urdf_file)
    viewer = RobotViewer(mapping.robot, urdf=mapping)
    j = mapping.links["fore"].frame
    path = f"frames/{j}/visual/fore.0"
    assert f"{ROOT}/{path}" in viewer.scene_paths()
    obj = umsgpack.unpackb(_node(viewer, path)["object"])["object"]
    assert obj["geometries"][0]["format"] == "stl"
    assert obj["materials"][0]["color"] == 0xFF0000
    local = _matrix(_node(viewer, path)["transform"])
    visual_origin = origin_matrix((0.1, 0.02, -0.03), (0.3, -0.2, 0.5))
    scale = np.diag([0.5, 0.25, 2.0, 1.0])
    for q1, q2 in ((0.0, 0.0), (0.7, -1.1), (-2.0, 0.4)):
        viewer.set_configuration({mapping.robot.frame(mapping.joints["shoulder"]).q.name: q1,
                                  mapping.robot.frame(mapping.joints["elbow"]).q.name: q2})
        frame = _matrix(_node(viewer, f"frames/{j}")["transform"])
        assert np.allclose(frame, viewer.frame_transforms()[j], atol=1e-12)
        # the MDH frame × the node's placement = the URDF link pose × visual origin × scale
        assert np.allclose(frame @ local, _urdf_pose(q1, q2) @ visual_origin @ scale,
                           atol=1e-9)
    # the placement is the mapping's link offset times the visual origin
    assert np.allclose(local, mapping.links["fore"].offset @ visual_origin @ scale, atol=1e-12)


def test_primitives_are_drawn_too(urdf_file):
    mapping = read_urdf(urdf_file)
    viewer = RobotViewer(mapping.robot, urdf=mapping)
    tool = mapping.links["tool"]
    node = _node(viewer, f"frames/{tool.frame}/visual/tool.0")
    assert umsgpack.unpackb(node["object"])["object"]["geometries"][0]["type"] == "BoxGeometry"
    assert np.allclose(_matrix(node["transform"]), tool.offset, atol=1e-12)
    upper = _node(viewer, f"frames/{mapping.links['upper'].frame}/visual/upper.0")
    geometry = umsgpack.unpackb(upper["object"])["object"]["geometries"][0]
    assert geometry["type"] == "CylinderGeometry"


def test_toggle_hides_and_shows_the_meshes(urdf_file):
    mapping = read_urdf(urdf_file)
    viewer = RobotViewer(mapping.robot, urdf=mapping)
    frames = sorted({v.frame for v in urdf_visuals(mapping)})
    assert len(frames) == 3 and viewer.has_meshes
    assert all(_visible(viewer, j) is True for j in frames)
    toggle = viewer.mesh_toggle()
    assert toggle.value == "meshes"
    toggle.value = "frames only"
    assert viewer.meshes is False
    assert all(_visible(viewer, j) is False for j in frames)
    # the frames themselves are not hidden
    assert all(not _node(viewer, f"frames/{j}")["properties"] for j in frames)
    viewer.meshes = True
    assert toggle.value == "meshes"
    assert all(_visible(viewer, j) is True for j in frames)


def test_frames_only_at_first_and_in_the_live_view(urdf_file, monkeypatch):
    mapping = read_urdf(urdf_file)
    viewer = RobotViewer(mapping.robot, urdf=mapping, meshes=False)
    j = mapping.links["fore"].frame
    assert _visible(viewer, j) is False
    assert viewer.mesh_toggle().value == "frames only"
    monkeypatch.setattr(RobotViewer, "frame_url", lambda self, connection=None: "http://x/")
    live = viewer.show()
    toggles = [w for w in live.children[1].children[0].children
               if "symoro-mesh-toggle" in getattr(w, "_dom_classes", ())]
    assert toggles == [viewer.mesh_toggle()]


def test_a_plain_robot_has_no_meshes_nor_toggle(monkeypatch):
    from symoro.robot import Robot

    viewer = RobotViewer(Robot.serial(2, d=[0, 1]))
    assert not viewer.has_meshes
    assert not [p for p in viewer.scene_paths() if "/visual/" in p]
    monkeypatch.setattr(RobotViewer, "frame_url", lambda self, connection=None: "http://x/")
    assert viewer.show().children[1].children[0] is viewer.sliders()


def test_another_robot_is_drawn_without_the_meshes(urdf_file):
    mapping = read_urdf(urdf_file)
    viewer = RobotViewer(mapping.robot, urdf=mapping)
    viewer.set_robot(mapping.robot.subs({}))
    assert not [p for p in viewer.scene_paths() if "/visual/" in p]


def test_a_mesh_that_cannot_be_read_is_left_out_with_a_warning(urdf_file):
    (urdf_file.parent / "meshes" / "cube.stl").unlink()
    mapping = read_urdf(urdf_file)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        viewer = RobotViewer(mapping.robot, urdf=mapping)
    messages = [str(w.message) for w in caught if issubclass(w.category, UrdfWarning)]
    assert len(messages) == 1 and "fore" in messages[0] and "cube.stl" in messages[0]
    paths = viewer.scene_paths()
    assert not [p for p in paths if "fore.0" in p]
    assert [p for p in paths if p.endswith("/visual/tool.0")]


# -- the <collision> geometry, and the meshes in the PNG picture -------------------------------
def _with_collision(urdf_file):
    """The URDF of the fixture with a <collision> on the forearm: the cube, unscaled."""
    text = urdf_file.read_text().replace(
        '</visual>\n  </link>\n  <link name="tool">',
        '</visual>\n    <collision><geometry><mesh filename="meshes/cube.stl"/></geometry>'
        '</collision>\n  </link>\n  <link name="tool">')
    assert "<collision>" in text
    urdf_file.write_text(text)
    return read_urdf(urdf_file)


def test_the_collision_geometry_is_drawn_instead_of_the_visuals(urdf_file):
    mapping = _with_collision(urdf_file)
    viewer = RobotViewer(mapping.robot, urdf=mapping, geometry="collision")
    fore = mapping.links["fore"].frame
    assert [p for p in viewer.scene_paths() if "/visual/" in p] == [
        f"{ROOT}/frames/{fore}/visual/fore.0"]  # only the forearm has a collision
    # no visual origin and no scale: the placement is the link's offset alone
    local = _matrix(_node(viewer, f"frames/{fore}/visual/fore.0")["transform"])
    assert np.allclose(local, mapping.links["fore"].offset, atol=1e-12)
    with pytest.raises(ValueError, match="'visual' or 'collision'"):
        urdf_visuals(mapping, geometry="collisions")


def test_the_picture_draws_the_stl_meshes_where_the_scene_has_them(urdf_file, monkeypatch):
    import mpl_toolkits.mplot3d.art3d as art3d

    drawn = []

    class Recorder(art3d.Poly3DCollection):
        def __init__(self, verts, *args, **kwargs):
            drawn.append(np.array(verts))
            super().__init__(verts, *args, **kwargs)

    monkeypatch.setattr(art3d, "Poly3DCollection", Recorder)
    mapping = _with_collision(urdf_file)
    q1, q2 = 0.7, -1.1
    names = {"shoulder": q1, "elbow": q2}
    q = {mapping.robot.frame(mapping.joints[k]).q.name: v for k, v in names.items()}
    viewer = RobotViewer(mapping.robot, urdf=mapping, geometry="collision", q=q)
    with_meshes = viewer.snapshot_png()
    (triangles,) = drawn
    # the cube's 12 triangles at the forearm's URDF pose (the scene's world is the URDF's:
    # Z of the robot is the identity here), computed from the URDF alone
    cube = [np.array([float(x) for x in line.split()[1:]])
            for line in _cube_stl().splitlines() if line.strip().startswith("vertex")]
    pose = _urdf_pose(q1, q2)
    expected = (np.array(cube) @ pose[:3, :3].T + pose[:3, 3]).reshape(12, 3, 3)
    assert triangles.shape == (12, 3, 3)
    assert np.allclose(triangles, expected, atol=1e-6)  # float32 in a binary STL: here ASCII
    viewer.meshes = False
    assert viewer.snapshot_png() != with_meshes
    assert len(drawn) == 1  # frames only: no mesh drawn


def test_the_picture_leaves_out_other_formats(urdf_file, monkeypatch):
    # the visuals' STL renamed .obj: meshcat draws it, the picture does not
    meshes = urdf_file.parent / "meshes"
    (meshes / "cube.stl").rename(meshes / "cube.obj")
    urdf_file.write_text(urdf_file.read_text().replace("cube.stl", "cube.obj"))
    mapping = read_urdf(urdf_file)
    on = RobotViewer(mapping.robot, urdf=mapping).snapshot_png()
    off = RobotViewer(mapping.robot, urdf=mapping, meshes=False).snapshot_png()
    assert on == off
