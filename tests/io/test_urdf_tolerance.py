"""What the URDF reader tolerates, what it keeps, what it refuses (issue 20, items 3, 5, 6).

Defects that touch neither the kinematics nor the inertia (what urdfdom reads without a
word) give a :class:`UrdfWarning` naming the file, line and element, and the robot loads;
everything that touches them is refused as before.  Numbers keep every bit of their
float64; only the snapping within ``tol`` changes a value, and the mapping lists it.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pinocchio as pin
import pytest
import sympy

import symoro as sm
from symoro.io.urdf import UrdfWarning, origin_matrix, rpy_angles

LINK = ('<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" '
        'iyy="0.1" iyz="0" izz="0.1"/></inertial>{visual}</link>')
JOINT = ('<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
         '<origin xyz="0.1 0.2 0.3"/>{axis}</joint>')


def _robot(visual: str = "", axis: str = '<axis xyz="0 0 1"/>') -> str:
    return ('<robot name="r">\n<link name="a"/>\n' + LINK.format(visual=visual) + "\n"
            + JOINT.format(axis=axis) + "\n</robot>")


TOLERATED = {
    "material inside geometry": (_robot('<visual><geometry><mesh filename="m.stl"/><material '
                                        'name="red"/></geometry></visual>'),
                                 "<material> inside <geometry> is not a shape"),
    "mesh scale of 4 numbers": (_robot('<visual><geometry><mesh filename="m.stl" '
                                       'scale="1 1 1 1"/></geometry></visual>'),
                                "has 4 numbers, not 3"),
    "two shapes": (_robot('<visual><geometry><box size="1 1 1"/><sphere radius="1"/>'
                          '</geometry></visual>'), "holds 2 shapes: the first is drawn"),
    "a colour of 3 numbers": (_robot('<visual><geometry><box size="1 1 1"/></geometry>'
                                     '<material name="m"><color rgba="1 0 0"/></material>'
                                     '</visual>'), "without 4 numbers"),
    "duplicated identical axis": (_robot(axis='<axis xyz="0 0 1"/><axis xyz="0 0 1"/>'),
                                  "<axis> appears 2 times, identically"),
}


@pytest.mark.parametrize("case", sorted(TOLERATED))
def test_visual_defects_warn_with_line_and_element_and_load(case):
    text, message = TOLERATED[case]
    with pytest.warns(UrdfWarning, match=message) as caught:
        mapping = sm.read_urdf(text)
    assert mapping.robot.nl == 1
    located = [str(w.message) for w in caught if message in str(w.message)][0]
    assert located.startswith("<string>, line ") and '<link name="b">' in located \
        or '<joint name="j">' in located
    pin.buildModelFromXML(text)  # urdfdom reads each of them too


@pytest.mark.parametrize("text, reason", [
    (_robot(axis='<axis xyz="0 0 1"/><axis xyz="0 1 0"/>'), "more than one <axis>"),
    (_robot(axis='<axis xyz="0 0 0"/>'), "zero length"),
    (_robot().replace('<origin xyz="0.1 0.2 0.3"/>', '<origin xyz="0.1 0.2"/>'),
     "expected 3 number"),
    (_robot().replace('<mass value="1"/>', '<mass value="-1"/>'), "negative mass"),
    (_robot().replace('ixx="0.1"', 'ixx="nan"'), "not a decimal number|out of range"),
])
def test_what_touches_kinematics_or_inertia_stays_refused(text, reason):
    with pytest.raises(sm.UrdfError, match=reason) as caught:
        sm.read_urdf(text)
    assert caught.value.line is not None and caught.value.element


def test_blank_text_before_the_declaration_and_a_byte_order_mark():
    text = _robot()
    with pytest.warns(UrdfWarning, match="line 3: blank text before the XML declaration"):
        mapping = sm.read_urdf('\n\n<?xml version="1.0" encoding="UTF-8"?>\n' + text)
    assert mapping.robot.nl == 1
    # the lines of later errors stay those of the file
    with pytest.raises(sm.UrdfError) as caught, warnings.catch_warnings():
        warnings.simplefilter("ignore", UrdfWarning)
        sm.read_urdf('\n\n<?xml version="1.0"?>\n' + text.replace('ixx="0.1"', 'ixx="x"'))
    assert caught.value.line == 6
    assert sm.read_urdf("\ufeff" + text).robot.nl == 1  # a text, not a file name
    assert sm.read_urdf(b"\xef\xbb\xbf" + text.encode()).robot.nl == 1
    with pytest.raises(sm.UrdfError, match="other than UTF-8"):
        sm.read_urdf('\n<?xml version="1.0" encoding="latin-1"?>' + text)


@pytest.mark.parametrize("encoding", ["no-such-encoding", "x-unknown"])
def test_an_unknown_encoding_is_a_urdf_error(encoding):
    with pytest.raises(sm.UrdfError, match="cannot decode|not well-formed"):
        sm.read_urdf(f'<?xml version="1.0" encoding="{encoding}"?>{_robot()}'.encode())


def test_numbers_keep_full_precision_and_the_snaps_are_listed():
    """A length of 17 significant digits comes out as written; 1e-12 m becomes 0 and
    1.5707963267 (π/2 to 10 digits) π/2 exactly, both listed with what they were."""
    text = ('<robot name="r"><link name="a"/><link name="b"/><link name="c"/>'
            '<joint name="j1" type="continuous"><parent link="a"/><child link="b"/>'
            '<axis xyz="0 0 1"/></joint><joint name="j2" type="continuous">'
            '<parent link="b"/><child link="c"/><origin xyz="0.12345678901234567 1e-12 0" '
            'rpy="1.5707963267 0 0"/><axis xyz="0 0 1"/></joint></robot>')
    mapping = sm.read_urdf(text)
    frame = mapping.robot.frame(2)
    assert float(frame.d) == 0.12345678901234567
    assert frame.alpha in (sympy.pi / 2, -sympy.pi / 2)
    where = {snap.where: snap for snap in mapping.snapped}
    alpha = where["alpha of the frame of joint 'j2'"]
    assert abs(alpha.exact) == math.pi / 2 and abs(alpha.value) == 1.5707963267
    assert alpha.residual == alpha.exact - alpha.value and 0 < abs(alpha.residual) < 1e-10
    assert any(s.exact == 0.0 and abs(s.value) == pytest.approx(1e-12) for s in mapping.snapped)
    # a stricter tol keeps what was snapped, as it was in the file
    strict = sm.read_urdf(text, tol=1e-13)
    assert not any(s.where == "alpha of the frame of joint 'j2'" for s in strict.snapped)


def test_compile_returns_the_zero_outputs():
    """A massless last link: GAM3 is 0, in the compiled functions as in numeric()."""
    robot = sm.Robot.serial(3, alpha=[0, 0, 0], d=[0, 1, 1])
    zeros = {key: 0 for key in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M",
                                "IA", "FS", "FV", "FX", "FY", "FZ", "CX", "CY", "CZ")}
    model = sm.idm(robot.replace_link(3, **zeros))
    values = {s.name: 0.3 for s in model.inputs}
    expected = model.numeric(values)[:, 0]
    for backend in ("numpy", "c"):
        try:
            out = model.compile(backend=backend)(**values)
        except sm.runtime.cbackend.CompilerNotFoundError:
            continue
        assert list(out) == ["GAM1", "GAM2", "GAM3"] and out["GAM3"] == 0.0
        assert [out[k] for k in ("GAM1", "GAM2", "GAM3")] == pytest.approx(expected)
    assert "'GAM3': 0.0" in model.to_python() or '"GAM3": 0.0' in model.to_python()


def test_rpy_of_a_rotation_near_the_gimbal_lock_gives_it_back():
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(2000):
        rpy = rng.uniform(-math.pi, math.pi, 3)
        rpy[1] = math.copysign(math.pi / 2, rpy[1]) - 10 ** rng.uniform(-14, -2)
        R = origin_matrix(rpy=rpy)[:3, :3]
        worst = max(worst, float(np.abs(origin_matrix(rpy=rpy_angles(R))[:3, :3] - R).max()))
    assert worst < 2e-15


def test_saved_files_are_read_by_urdfdom():
    """A continuous joint read without a <limit> is written without one (urdfdom refuses
    an empty <limit/>), and a point mass's inertia is written as exact zeros."""
    text = ('<robot name="r"><link name="a"/><link name="b"><inertial><origin xyz="0.3 0.1 0"/>'
            '<mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
            '</inertial></link><joint name="j" type="continuous"><parent link="a"/>'
            '<child link="b"/><axis xyz="0 0 1"/></joint></robot>')
    mapping = sm.read_urdf(text)
    saved = sm.save_urdf(mapping.robot, limits=mapping.limits)
    assert "<limit" not in saved and 'ixx="0"' in saved and "e-1" not in saved
    pin.buildModelFromXML(saved)
    again = sm.read_urdf(saved)
    assert again.limits[1].effort is None and again.robot.link(1).M == 2.0
