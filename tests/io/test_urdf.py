"""URDF reading: the XML refused or accepted, the tree → MDH rules, on hand-written files.

Hostile and malformed files each give one UrdfError naming the file, line and element;
nothing is fetched, expanded or executed.  The rules of the conversion (common normal,
γ and b in trees, joint variables equal to the URDF positions, offsets, fixed frames,
prismatic axes, limits, locking, merging, symbolic constants, inertia) are checked on
small robots whose tables are known, and numerically against Pinocchio on random URDFs.
"""

from __future__ import annotations

import math
import socket
import warnings

import numpy as np
import pinocchio as pin
import pytest
import sympy
from urdf_reference import compare_dynamics, compare_kinematics, random_urdf, reference_model

import symoro as sm
from symoro.io import urdf as urdf_module
from symoro.io.urdf import UrdfError, origin_matrix, parse_urdf, rpy_angles
from symoro.io.urdf_mdh import UrdfWarning, read_urdf

INERTIA = '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>'


def joint(name, parent, child, kind="revolute", xyz="0 0 0", rpy="0 0 0", axis="0 0 1",
          extra=""):
    limit = ('<limit lower="-1" upper="1" effort="1" velocity="1"/>'
             if kind in ("revolute", "prismatic") else "")
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
            f'{limit}{extra}</joint>')


def robot(*items, links=None, name="test"):
    names = links or sorted({part.split('"')[1] for item in items
                             for part in item.split("link=")[1:]})
    body = "".join(f'<link name="{n}"/>' for n in names)
    return f'<robot name="{name}">{body}{"".join(items)}</robot>'


def arm(*joints_):
    """A chain base → l1 → l2 … of the given joints (name, kind, xyz, rpy, axis)."""
    items = []
    for k, spec in enumerate(joints_, start=1):
        kind, xyz, rpy, axis = spec
        items.append(joint(f"j{k}", "base" if k == 1 else f"l{k - 1}", f"l{k}", kind, xyz,
                           rpy, axis))
    return robot(*items)


# -- the XML: refused ------------------------------------------------------------------------

def _error(text_or_path) -> UrdfError:
    with pytest.raises(UrdfError) as info:
        read_urdf(text_or_path)
    return info.value


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE robot [
 <!ENTITY lol "lol">
 <!ENTITY lol1 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
 <!ENTITY lol2 "&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;&lol1;">
 <!ENTITY lol9 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
]>
<robot name="&lol9;"><link name="a"/></robot>"""


@pytest.fixture
def listener():
    """A TCP port on the loopback that records whether anything connected to it."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    server.setblocking(False)
    yield server.getsockname()[1], server
    server.close()


def _nothing_connected(server: socket.socket) -> bool:
    try:
        server.accept()
    except BlockingIOError:
        return True
    return False


def test_entity_expansion_is_refused():
    error = _error(BILLION_LAUGHS)
    assert "refused" in error.reason and error.line is not None and error.line <= 3
    assert "lol" not in str(error)


def test_external_entity_is_refused_and_not_read(tmp_path, listener):
    port, server = listener
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET")
    for system in (secret.as_uri(), f"http://127.0.0.1:{port}/x"):
        text = (f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY x SYSTEM "{system}">]>'
                '<robot name="&x;"><link name="a"/></robot>')
        error = _error(text)
        assert "refused" in error.reason and "TOP-SECRET" not in str(error)
    assert _nothing_connected(server)


def test_external_dtd_and_parameter_entities_are_not_fetched(listener):
    port, server = listener
    for doctype in (f'<!DOCTYPE robot SYSTEM "http://127.0.0.1:{port}/robot.dtd">',
                    f'<!DOCTYPE robot [<!ENTITY % p SYSTEM "http://127.0.0.1:{port}/p"> %p;]>'):
        error = _error(f'<?xml version="1.0"?>\n{doctype}\n<robot name="r"><link name="a"/>'
                       '</robot>')
        assert "refused" in error.reason and error.line == 2
    assert _nothing_connected(server)


def test_xinclude_is_not_processed(tmp_path):
    secret = tmp_path / "secret.urdf"
    secret.write_text('<link name="stolen"/>')
    text = ('<robot name="r" xmlns:xi="http://www.w3.org/2001/XInclude">'
            f'<xi:include href="{secret.as_uri()}"/><link name="a"/><link name="b"/>'
            + joint("j", "a", "b") + "</robot>")
    assert list(parse_urdf(text).links) == ["a", "b"]


def test_nothing_is_executed(tmp_path):
    marker = tmp_path / "ran"
    payload = f"__import__('os').system('touch {marker}')"
    text = robot(joint("j", "a", "b", xyz="0 0 __import__('os').system('id')"),
                 links=["a", "b"])
    assert "not a decimal number" in _error(text).reason
    mapping = read_urdf(robot(joint(payload[:60], "a", "b"), links=["a", "b"],
                              name="x"))
    assert list(mapping.joints) == [payload[:60]] and not marker.exists()


MALFORMED = {
    "unclosed": ('<robot name="r"><link name="a"></robot>', "not well-formed", None),
    "root": ('<urdf name="r"/>', "expected <robot>", "<urdf"),
    "robot name": ('<robot><link name="a"/></robot>', "'name' is missing", "<robot>"),
    "no link": ('<robot name="r"/>', "no <link>", "<robot"),
    "duplicate link": (robot(links=["a", "a"]), "second link named 'a'", '<link name="a">'),
    "duplicate joint": (robot(joint("j", "a", "b"), joint("j", "b", "c")),
                        "second joint named 'j'", '<joint name="j">'),
    "unknown link": (robot(joint("j", "a", "ghost"), links=["a"]),
                     "'ghost' is not a <link>", '<joint name="j">'),
    "own parent": (robot(joint("j", "a", "a"), links=["a"]), "its own parent",
                   '<joint name="j">'),
    "no parent": ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" '
                  'type="fixed"><child link="b"/></joint></robot>', "<parent> is missing",
                  '<joint name="j">'),
    "unknown type": (robot(joint("j", "a", "b", kind="helical")), "unknown joint type",
                     '<joint name="j">'),
    "no type": (robot(joint("j", "a", "b", kind="")), "'type' is missing",
                '<joint name="j">'),
    "floating": (robot(joint("j", "a", "b", kind="floating")), "not supported",
                 '<joint name="j">'),
    "planar": (robot(joint("j", "a", "b", kind="planar")), "not supported",
               '<joint name="j">'),
    "zero axis": (robot(joint("j", "a", "b", axis="0 0 0")), "zero length",
                  '<joint name="j"> <axis>'),
    "axis of two numbers": (robot(joint("j", "a", "b", axis="0 1")), "expected 3 number",
                            '<joint name="j"> <axis>'),
    "nan": (robot(joint("j", "a", "b", xyz="0 nan 0")), "not a decimal number",
            '<joint name="j"> <origin>'),
    "inf": (robot(joint("j", "a", "b", xyz="0 1e999 0")), "out of range",
            '<joint name="j"> <origin>'),
    "hex": (robot(joint("j", "a", "b", rpy="0x10 0 0")), "not a decimal number",
            '<joint name="j"> <origin>'),
    "underscore": (robot(joint("j", "a", "b", rpy="1_0 0 0")), "not a decimal number",
                   '<joint name="j"> <origin>'),
    "two origins": ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" '
                    'type="fixed"><parent link="a"/><child link="b"/><origin/><origin xyz="1 0 0"/>'
                    '</joint></robot>', "more than one <origin>", '<joint name="j">'),
    "inertial without mass": ('<robot name="r"><link name="a"><inertial>' + INERTIA
                              + '</inertial></link></robot>', "without <mass>",
                              '<link name="a"> <inertial>'),
    "inertial without inertia": ('<robot name="r"><link name="a"><inertial><mass value="1"/>'
                                 '</inertial></link></robot>', "without <inertia>",
                                 '<link name="a"> <inertial>'),
    "negative mass": ('<robot name="r"><link name="a"><inertial><mass value="-1"/>' + INERTIA
                      + '</inertial></link></robot>', "negative mass",
                      '<link name="a"> <mass>'),
    "negative inertia": ('<robot name="r"><link name="a"><inertial><mass value="1"/>'
                         '<inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'
                         '</inertial></link></robot>', "negative moment",
                         '<link name="a"> <inertia>'),
    "missing inertia entry": ('<robot name="r"><link name="a"><inertial><mass value="1"/>'
                              '<inertia ixx="1" iyy="1" izz="1"/></inertial></link></robot>',
                              "'ixy' is missing", '<link name="a"> <inertia>'),
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_urdf_gives_one_error_naming_the_element(case):
    text, reason, element = MALFORMED[case]
    error = _error(text)
    assert reason in error.reason, str(error)
    assert error.file == "<string>" and error.line == 1
    if element is not None:
        assert error.element is not None and error.element.startswith(element), str(error)
    assert str(error).startswith("<string>, line 1")


def test_error_names_the_file_and_the_line(tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text('<robot name="r">\n  <link name="a"/>\n  <link name="b"/>\n'
                    '  <joint name="knee" type="revolute">\n    <parent link="a"/>\n'
                    '    <child link="b"/>\n    <axis xyz="0 0 0"/>\n  </joint>\n</robot>\n')
    error = _error(path)
    assert error.file == str(path) and error.line == 7
    assert str(error) == (f'{path}, line 7, <joint name="knee"> <axis>: the axis (0.0, 0.0, '
                          '0.0) has zero length')
    assert "cannot read" in _error(tmp_path / "missing.urdf").reason


TREES = {
    "two parents": (robot(joint("j1", "a", "c"), joint("j2", "b", "c"), links=["a", "b", "c"]),
                    "already the child of joint 'j1'", '<joint name="j2">'),
    "cycle without root": (robot(joint("j1", "a", "b"), joint("j2", "b", "a")),
                           "form a cycle", None),
    "cycle": (robot(joint("j0", "r", "a"), joint("j1", "b", "c"), joint("j2", "c", "b"),
                    links=["r", "a", "b", "c"]), "joint cycle", '<joint name="j2">'),
    "two roots": (robot(joint("j1", "a", "b"), joint("j2", "c", "d")), "2 separate trees",
                  '<link name="c">'),
    "mimic": (robot(joint("j1", "a", "b"),
                    joint("j2", "b", "c", extra='<mimic joint="j1" multiplier="1"/>')),
              "mimic joint (it follows 'j1')", '<joint name="j2">'),
    "no moving joint": (robot(joint("j", "a", "b", kind="fixed")), "no moving joint", None),
}


@pytest.mark.parametrize("case", sorted(TREES))
def test_trees_only(case):
    text, reason, element = TREES[case]
    error = _error(text)
    assert reason in error.reason, str(error)
    assert error.element == (element if element is None else error.element)
    if element is not None:
        assert error.element == element and error.line == 1


def test_bounds(monkeypatch, tmp_path):
    monkeypatch.setattr(urdf_module, "MAX_URDF_BYTES", 100)
    assert "more than the 100" in _error(robot(joint("j", "a", "b"))).reason
    path = tmp_path / "big.urdf"
    path.write_text(robot(joint("j", "a", "b")))
    assert "more than the 100" in _error(path).reason
    monkeypatch.setattr(urdf_module, "MAX_URDF_BYTES", 10**7)
    monkeypatch.setattr(urdf_module, "MAX_URDF_ELEMENTS", 50)
    error = _error('<robot name="r">' + '<link name="x"/>' * 60 + "</robot>")
    assert "more than 50 XML elements" in error.reason and error.line == 1


def test_too_many_frames_stops_before_building():
    chain = [joint(f"j{k}", f"l{k}", f"l{k + 1}") for k in range(1001)]
    assert "1001 MDH frames" in _error(robot(*chain)).reason


# -- placements ------------------------------------------------------------------------------

def test_origin_rpy_round_trip(rng):
    for _ in range(50):
        rpy = rng.uniform(-3, 3, 3) * np.array([1, 0.5, 1])
        T = origin_matrix(rng.normal(size=3), rpy)
        assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-14)
        again = origin_matrix(T[:3, 3], rpy_angles(T[:3, :3]))
        assert np.allclose(again, T, atol=1e-12)
    # roll about x, then pitch about y, then yaw about z (fixed axes): URDF's convention
    T = origin_matrix(rpy=(math.pi / 2, 0, 0))
    assert np.allclose(T[:3, :3] @ [0, 1, 0], [0, 0, 1])
    T = origin_matrix(rpy=(0, math.pi / 2, 0))
    assert np.allclose(T[:3, :3] @ [0, 0, 1], [1, 0, 0])


# -- the rules of the MDH frames -------------------------------------------------------------

def _table(mapping):
    return [(f.ant, f.sigma, f.gamma, f.b, f.alpha, f.d, f.theta, f.r)
            for f in mapping.robot.frames]


def test_planar_arm_parallel_axes():
    text = arm(("revolute", "0 0 0.2", "0 0 0", "0 0 1"),
               ("revolute", "0.5 0 0", "0 0 0", "0 0 1"),
               ("revolute", "0.4 0 0", "0 0 0", "0 0 1"))
    mapping = read_urdf(text, symbolic=True)
    th1, th2, th3 = mapping.robot.joint_variables
    D2, D3 = sympy.symbols("D2 D3", real=True)
    assert _table(mapping) == [(0, 0, 0, 0, 0, 0, th1, 0), (1, 0, 0, 0, 0, D2, th2, 0),
                               (2, 0, 0, 0, 0, D3, th3, 0)]
    assert mapping.values == {"D2": 0.5, "D3": 0.4, "G3": -9.81}
    assert mapping.robot.structure == sm.Structure.SIMPLE
    assert [float(v) for v in mapping.robot.Z][3::4] == [0.0, 0.0, 0.2, 1.0]


def test_frame_zero_is_frame_one_at_zero_and_offsets_keep_the_urdf_positions():
    # the URDF joint frames are turned about the axes: the MDH variables still equal the
    # URDF positions, and the turns become constant offsets of θ
    text = arm(("revolute", "0 0 0", "0 0 0.7", "0 0 1"),
               ("revolute", "0 0 0.3", "1.5707963267948966 0 0.4", "0 0 1"))
    mapping = read_urdf(text)
    assert all(getattr(mapping.robot.frame(1), k) == 0 for k in ("gamma", "b", "alpha", "d",
                                                                 "r"))
    assert mapping.robot.frame(1).theta == mapping.robot.frame(1).q
    assert compare_kinematics(mapping, np.random.default_rng(1)) < 1e-12


def test_axis_sign_is_kept():
    text = arm(("revolute", "0 0 0", "0 0 0", "0 0 -1"),
               ("prismatic", "0.3 0 0", "0 0 0", "0 -1 0"))
    mapping = read_urdf(text)
    robot_ = mapping.robot
    Z = np.array([float(v) for v in robot_.Z]).reshape(4, 4)
    assert np.allclose(Z[:3, 2], [0, 0, -1])          # z1 = z0 along the URDF axis, sign kept
    assert robot_.frame(2).sigma == 1 and robot_.frame(2).r == robot_.frame(2).q
    assert compare_kinematics(mapping, np.random.default_rng(2)) < 1e-12


def test_intersecting_axes_and_successor_rules():
    # a spherical wrist: three axes through one point
    text = arm(("revolute", "0 0 0", "0 0 0", "0 0 1"),
               ("revolute", "0 0 0.5", "0 0 0", "0 1 0"),
               ("revolute", "0 0 0", "0 0 0", "1 0 0"))
    mapping = read_urdf(text)
    for frame in mapping.robot.frames:
        assert frame.d == 0 and frame.b == 0 and frame.gamma == 0
        assert frame.alpha in (0, sympy.pi / 2, -sympy.pi / 2)
    assert mapping.robot.frame(2).r == 0 and float(mapping.robot.Z[11]) == 0.5


def test_tree_gets_gamma_and_b_on_the_second_branch():
    text = robot(joint("torso", "base", "chest", axis="0 0 1"),
                 joint("left", "chest", "larm", xyz="0 0.2 0.5", axis="0 1 0"),
                 joint("right", "chest", "rarm", xyz="0 -0.2 0.6", axis="1 0 0"))
    mapping = read_urdf(text)
    first, second = mapping.robot.frame(2), mapping.robot.frame(3)
    assert (first.ant, second.ant) == (1, 1) and mapping.joints == {
        "torso": 1, "left": 2, "right": 3}
    assert first.gamma == 0 and first.b == 0
    assert second.gamma != 0 or second.b != 0
    assert mapping.robot.structure == sm.Structure.TREE
    assert compare_kinematics(mapping, np.random.default_rng(3)) < 1e-12


def test_branch_frames_are_consecutive():
    text = robot(joint("a1", "base", "a", axis="0 0 1"), joint("b1", "base", "b", axis="1 0 0"),
                 joint("a2", "a", "a_2", axis="0 1 0"), joint("b2", "b", "b_2", axis="0 1 0"))
    mapping = read_urdf(text)
    assert mapping.joints == {"a1": 1, "a2": 2, "b1": 3, "b2": 4}
    assert [f.ant for f in mapping.robot.frames] == [0, 1, 0, 3]


def test_prismatic_axis_is_moved_to_cut_its_antecedent():
    text = arm(("revolute", "0 0 0", "0 0 0", "0 0 1"),
               ("prismatic", "0.3 0.2 0.1", "0 0 0", "1 0 0"))
    mapping = read_urdf(text)
    assert mapping.robot.frame(2).d == 0 and mapping.robot.frame(2).sigma == 1
    assert compare_kinematics(mapping, np.random.default_rng(4)) < 1e-12


def test_fixed_links_are_fixed_frames_at_the_urdf_link_frames():
    text = robot(joint("j1", "base", "l1"), joint("tool", "l1", "flange", kind="fixed",
                                                  xyz="0.1 0.2 0.3", rpy="0.3 0.2 0.1"),
                 joint("j2", "l1", "l2", xyz="0.5 0 0", axis="0 1 0"),
                 joint("mount", "base", "plate", kind="fixed", xyz="1 0 0"))
    mapping = read_urdf(text)
    robot_ = mapping.robot
    assert [f.sigma for f in robot_.frames] == [0, 0, 2]
    assert mapping.links["flange"].frame == 3 and robot_.frame(3).ant == 1
    assert np.allclose(mapping.links["flange"].offset, np.eye(4), atol=1e-12)
    assert mapping.links["plate"].frame == 0           # welded to the base
    assert mapping.frame_names()[3] == "flange"
    merged = read_urdf(text, merge_fixed=True)
    assert merged.robot.nf == 2 and merged.links["flange"].frame == 1
    for m in (mapping, merged):
        assert compare_kinematics(m, np.random.default_rng(5)) < 1e-12


def test_limits_are_kept():
    text = robot(joint("j1", "a", "b", extra=""),
                 joint("j2", "b", "c", kind="continuous"),
                 joint("j3", "c", "d", kind="prismatic"))
    limits = read_urdf(text).limits
    assert limits[1].joint == "j1" and (limits[1].lower, limits[1].upper) == (-1.0, 1.0)
    assert (limits[1].effort, limits[1].velocity) == (1.0, 1.0)
    assert limits[2].lower is None and limits[2].upper is None
    assert limits[3].upper == 1.0


def test_lock_holds_joints_and_mimic_joints():
    text = robot(joint("j1", "a", "b"), joint("j2", "b", "c", xyz="0.3 0 0", axis="0 1 0"),
                 joint("finger", "c", "d", kind="prismatic", xyz="0 0 0.1", axis="1 0 0"),
                 joint("twin", "c", "e", kind="prismatic", xyz="0 0 0.1", axis="-1 0 0",
                       extra='<mimic joint="finger"/>'))
    with pytest.raises(UrdfError, match="lock="):
        read_urdf(text)
    mapping = read_urdf(text, lock={"finger": 0.02, "twin": 0.02})
    assert list(mapping.joints) == ["j1", "j2"] and mapping.robot.nf == 4
    assert compare_kinematics(mapping, np.random.default_rng(6)) < 1e-12
    with pytest.raises(UrdfError, match="'nope' is not a moving joint"):
        read_urdf(text, lock={"nope": 0.0})


def test_gravity_is_given_in_frame_zero():
    # the first axis is horizontal: frame 0 is turned, gravity is not along its z
    text = arm(("revolute", "0 0 1", "0 0 0", "1 0 0"), ("revolute", "0 0.5 0", "0 0 0",
                                                         "1 0 0"))
    robot_ = read_urdf(text).robot
    Z = np.array([float(v) for v in robot_.Z]).reshape(4, 4)
    G = np.array([float(g) for g in robot_.G])
    assert np.allclose(Z[:3, :3] @ G, [0, 0, -9.81])
    assert sum(g != 0 for g in robot_.G) == 1           # exact zeros elsewhere


def test_inertia_is_moved_to_the_frame_origin():
    # a point mass at (0.1, 0.2, 0.3) of the link frame, which is the MDH frame here
    text = ('<robot name="p"><link name="a"/><link name="b"><inertial>'
            '<origin xyz="0.1 0.2 0.3"/><mass value="2"/>'
            '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
            + joint("j", "a", "b") + "</robot>")
    link = read_urdf(text).robot.link(1)
    c = np.array([0.1, 0.2, 0.3])
    J = 2 * ((c @ c) * np.eye(3) - np.outer(c, c))
    assert np.allclose(np.array(link.inertia.tolist(), dtype=float), J)
    assert [float(v) for v in link.first_moment] == pytest.approx(list(2 * c))
    assert float(link.M) == 2 and link.FX == 0 and link.IA == 0


def test_symbolic_constants_and_their_values():
    text = ('<robot name="s"><link name="a"/><link name="b"><inertial><mass value="3"/>'
            + INERTIA + '</inertial></link><link name="c"/><link name="d"/><link name="e"/>'
            + joint("j1", "a", "b", rpy="0 0 0.3")
            + joint("j2", "b", "c", xyz="0.2 0 0.1", rpy="0.4 0 0")
            + joint("j3", "c", "d", kind="prismatic", xyz="0 0 0.3", rpy="0 0 0.2",
                    extra='<dynamics damping="0.5" friction="0.1"/>')
            + joint("j4", "d", "e", xyz="0 0.1 0.25", axis="1 0 0")
            + "</robot>")
    symbolic = read_urdf(text, symbolic=True)
    numeric = read_urdf(text)
    assert symbolic.numeric_robot == numeric.robot
    assert {"AL2", "D2", "OR3", "M1", "XX1", "FV3", "FS3", "G3"} <= set(symbolic.values)
    assert all(type(v) is float for v in symbolic.values.values())
    r3, OR3 = sympy.symbols("r3 OR3", real=True)
    assert symbolic.robot.frame(3).r == r3 + OR3
    dgm = sm.fast_dgm(symbolic.robot, -1, 4)
    assert {"D2", "AL2", "OR3"} <= {s.name for s in dgm.inputs}
    idm = sm.idm(symbolic.robot)
    assert {"ZZ1", "FV3", "FS3"} <= {s.name for s in idm.inputs}
    state = {s.name: 0.3 for s in symbolic.robot.state_symbols()}
    ours = idm.evaluate({**state, **symbolic.values})
    theirs = sm.idm(numeric.robot).evaluate(state)
    assert ours == pytest.approx(theirs, rel=1e-12)


def test_right_angles_and_zeros_are_exact():
    text = arm(("revolute", "0 0 0", "0 0 0", "0 0 1"),
               ("revolute", "1e-12 0 0.4", "1.5707963267949 0 0", "0 0 1"))
    frame = read_urdf(text).robot.frame(2)
    assert frame.alpha == sympy.pi / 2 and frame.d == 0
    with pytest.warns(UrdfWarning, match="tol=1e-05 would make them exact"):
        frame = read_urdf(arm(("revolute", "0 0 0", "0 0 0", "0 0 1"),
                              ("revolute", "0 0 0.4", "1.5708 0 0", "0 0 1"))).robot.frame(2)
    assert frame.alpha.is_Float
    frame = read_urdf(arm(("revolute", "0 0 0", "0 0 0", "0 0 1"),
                          ("revolute", "0 0 0.4", "1.5708 0 0", "0 0 1")),
                      tol=1e-4).robot.frame(2)
    assert frame.alpha == sympy.pi / 2


def test_almost_parallel_axes_warn_of_a_far_common_normal():
    text = arm(("revolute", "0 0 0", "0 0 0", "0 0 1"),
               ("revolute", "0.3 0 0", "0 2e-7 0", "0 0 1"))
    with pytest.warns(UrdfWarning, match="almost parallel"):
        mapping = read_urdf(text)
    assert compare_kinematics(mapping, np.random.default_rng(7)) < 1e-9
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert read_urdf(text, tol=1e-6).robot.frame(2).alpha == 0


# -- random URDFs against Pinocchio -----------------------------------------------------------

def test_random_urdf_trees_against_pinocchio(rng):
    for k in range(8):
        text = random_urdf(rng, int(rng.integers(2, 8)), tree=k % 2 == 0, name=f"r{k}")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UrdfWarning)
            mapping = read_urdf(text, merge_fixed=k % 3 == 2)
        assert reference_model(mapping).nv == len(mapping.joints)
        assert compare_kinematics(mapping, rng) < 1e-10, text
        assert compare_dynamics(mapping, rng, count=5) < 1e-9, text


def test_joint_positions_are_the_mdh_joint_variables(rng):
    # the URDF's own motion (child = parent · origin · motion(axis, q)) against the DGM
    text = random_urdf(rng, 5, tree=False, fixed=0.0, special=0.0)
    mapping = read_urdf(text)
    model = pin.buildModelFromXML(text)
    assert [model.names[i] for i in range(1, model.njoints)] == list(mapping.joints)
    assert compare_kinematics(mapping, rng) < 1e-10


# -- meshes ----------------------------------------------------------------------------------

def test_mesh_files_are_found_and_checked(tmp_path, monkeypatch):
    package = tmp_path / "share" / "my_robot"
    (package / "urdf").mkdir(parents=True)
    (package / "meshes").mkdir()
    (package / "meshes" / "arm.stl").write_bytes(b"solid arm\nendsolid arm\n")
    (package / "meshes" / "notes.txt").write_text("not a mesh")
    (tmp_path / "secret.stl").write_text("solid secret")
    path = package / "urdf" / "robot.urdf"
    path.write_text(robot(joint("j", "a", "b"), links=["a", "b"]))
    document = parse_urdf(path)
    found = (package / "meshes" / "arm.stl").resolve()
    resolve = urdf_module.resolve_mesh
    assert resolve("package://my_robot/meshes/arm.stl", document) == found
    assert resolve("../meshes/arm.stl", document) == found
    assert resolve(found.as_uri(), document) == found
    other = tmp_path / "elsewhere"
    other.mkdir()
    (other / "arm.stl").write_text("solid x")
    assert resolve("package://vendor/arm.stl", document,
                   package_dirs={"vendor": other}) == (other / "arm.stl").resolve()
    refused = {
        "package://unknown/meshes/arm.stl": "package 'unknown' not found",
        "http://127.0.0.1/arm.stl": "nothing is fetched",
        "package://my_robot/../../secret.stl": "outside the robot's folders",
        (tmp_path / "secret.stl").as_uri(): "outside the robot's folders",
        "/etc/passwd": "outside the robot's folders",
        "package://my_robot/meshes/notes.txt": "not a mesh",
        "package://my_robot/meshes/missing.stl": "no such file",
    }
    for filename, reason in refused.items():
        with pytest.raises(UrdfError, match=reason):
            resolve(filename, document)
    monkeypatch.setattr(urdf_module, "MAX_MESH_BYTES", 5)
    with pytest.raises(UrdfError, match="larger than 5 bytes"):
        resolve("package://my_robot/meshes/arm.stl", document)
    with pytest.raises(UrdfError, match="needs the URDF read from a file"):
        resolve("arm.stl", parse_urdf(robot(joint("j", "a", "b"), links=["a", "b"])))


def test_visuals_are_read():
    text = ('<robot name="v"><material name="red"><color rgba="1 0 0 1"/></material>'
            '<link name="a"><visual><origin xyz="0 0 0.1"/><geometry><box size="1 2 3"/>'
            '</geometry><material name="red"/></visual><visual><geometry>'
            '<mesh filename="package://p/m.dae" scale="0.001 0.001 0.001"/></geometry>'
            '</visual><visual><geometry><cylinder radius="0.1" length="0.5"/></geometry>'
            '</visual></link></robot>')
    box, mesh, cylinder = parse_urdf(text).links["a"].visuals
    assert box.kind == "box" and box.size == (1.0, 2.0, 3.0) and box.rgba == (1, 0, 0, 1)
    assert box.origin[2, 3] == 0.1
    assert mesh.kind == "mesh" and mesh.filename == "package://p/m.dae"
    assert mesh.scale == (0.001, 0.001, 0.001)
    assert cylinder.size == (0.1, 0.5)


def test_collisions_are_read_apart_from_the_visuals():
    text = ('<robot name="c"><link name="a"><visual><geometry><box size="1 2 3"/></geometry>'
            '</visual><collision><origin xyz="0 0.2 0"/><geometry>'
            '<mesh filename="package://p/m.stl"/></geometry></collision></link></robot>')
    link = parse_urdf(text).links["a"]
    assert [v.kind for v in link.visuals] == ["box"]
    (collision,) = link.collisions
    assert collision.kind == "mesh" and collision.filename == "package://p/m.stl"
    assert collision.origin[1, 3] == 0.2
