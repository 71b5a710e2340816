"""A seeded mutation fuzz of URDF files (issue 20, item 8): the only outcomes allowed are a
robot whose numbers are all finite and of a robot's magnitude, or one :class:`UrdfError`.

The mutants come from random URDF trees of the tests (fixed and floating bases): bytes
flipped, spans cut or doubled, numbers replaced by ``nan``, ``inf``, ``1e308``, ``1e999``,
``''`` or huge finite values, names swapped, axes zeroed, XML declarations with other or
unknown encodings.  ``SYMORO_FUZZ_EXAMPLES`` sets the number of mutants (3,000 by default;
each is a small file, read in milliseconds, so the loader's own limits keep every one short).
"""

from __future__ import annotations

import collections
import os
import re
import warnings

import numpy as np
import pytest
import sympy
from urdf_reference import random_urdf

import symoro as sm
from symoro.io.urdf import MAX_LENGTH, MAX_MASS

MUTANTS = int(os.environ.get("SYMORO_FUZZ_EXAMPLES", "3000"))
_NUMBER = re.compile(r"-?\d+\.?\d*(?:e-?\d+)?")
_REPLACEMENTS = ["nan", "inf", "-inf", "1e308", "-1e308", "1e999", "", "1e200", "1e-320",
                 "0", "1e7", "-1e300", "1e6", "NaN", "0x10", "1_0"]
#: No number of a robot loaded from a mutant may exceed this (lengths, masses and
#: products of them: MAX_LENGTH² × MAX_MASS, far below the float range).
_LARGEST = MAX_LENGTH ** 2 * MAX_MASS * 10


def _bases() -> list[str]:
    texts = [random_urdf(np.random.default_rng(seed), 6, name=f"r{seed}") for seed in range(4)]
    return texts + [random_urdf(np.random.default_rng(9), 5, base_inertia=True, name="fl")]


def _mutant(rng: np.random.Generator, text: str) -> bytes:
    kind = int(rng.integers(0, 7))
    data = bytearray(text.encode())
    if kind == 0:  # bytes flipped
        for _ in range(int(rng.integers(1, 4))):
            data[int(rng.integers(0, len(data)))] = int(rng.integers(0, 256))
        return bytes(data)
    if kind in (1, 2):  # a span cut, or doubled
        i = int(rng.integers(0, len(data)))
        j = i + int(rng.integers(1, 200))
        return bytes(data[:i] + data[j:]) if kind == 1 else bytes(data[:j] + data[i:j] + data[j:])
    if kind == 3:  # a number replaced
        numbers = list(_NUMBER.finditer(text))
        match = numbers[int(rng.integers(0, len(numbers)))]
        value = str(rng.choice(_REPLACEMENTS))
        return (text[:match.start()] + value + text[match.end():]).encode()
    if kind == 4:  # two names swapped
        names = re.findall(r'name="([^"]+)"', text)
        a, b = (str(x) for x in rng.choice(names, 2))
        swapped = text.replace(f'"{a}"', '"\0"').replace(f'"{b}"', f'"{a}"')
        return swapped.replace('"\0"', f'"{b}"').encode()
    if kind == 5:  # axes zeroed
        return re.sub(r'<axis xyz="[^"]*"', '<axis xyz="0 0 0"', text,
                      count=int(rng.integers(1, 3))).encode()
    encoding = str(rng.choice(["utf-16", "latin-1", "no-such-encoding", "ascii", "utf-8"]))
    return (f'<?xml version="1.0" encoding="{encoding}"?>' + text).encode()


def _largest_number(robot: sm.Robot) -> float:
    largest = 0.0
    for row in (*robot.frames, *robot.links, *robot.joints):
        for value in vars(row).values():
            if isinstance(value, sympy.Basic):
                for atom in value.atoms(sympy.Number):
                    largest = max(largest, abs(float(atom)))
    return largest


def test_every_mutant_loads_finite_or_is_refused_with_a_urdf_error():
    rng = np.random.default_rng(20261222)
    bases = _bases()
    outcomes: collections.Counter[str] = collections.Counter()
    for k in range(MUTANTS):
        data = _mutant(rng, bases[k % len(bases)])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # UrdfWarning, and RobotWarning of odd inertias
            try:
                mapping = sm.read_urdf(data, floating=k % len(bases) == len(bases) - 1)
            except sm.UrdfError as error:
                assert error.file == "<string>" and error.reason
                outcomes["refused"] += 1
                continue
        largest = _largest_number(mapping.numeric_robot)
        assert np.isfinite(largest) and largest < _LARGEST, (k, data[:300])
        outcomes["loaded"] += 1
    # the fuzz reaches both outcomes in numbers (a fuzz that only breaks the XML tests
    # nothing of the conversion)
    assert outcomes["loaded"] > MUTANTS // 10 and outcomes["refused"] > MUTANTS // 3, outcomes


_ARM = ('<robot name="r"><link name="a"/><link name="b"><inertial>{inertial}<mass '
        'value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'
        '</inertial></link><joint name="j" type="continuous"><parent link="a"/>'
        '<child link="b"/><axis xyz="0 0 1"/><dynamics damping="{damping}"/></joint></robot>')
_SANE = {"inertial": "", "mass": "1", "ixx": "1", "damping": "0.1"}


@pytest.mark.parametrize("field, value, reason", [
    ("inertial", '<origin xyz="2e6 0 0"/>',
     '<link name="b"> <origin>.*2e6 is more than the 1e.06 m'),
    ("mass", "1e12", "<mass>.*1e12 is more than the 1e.09 kg"),
    ("ixx", "1e300", "<inertia>.*1e300 is more than the 1e.15 kg m²"),
    ("damping", "1e308", "<dynamics>.*1e308 is more than the 1e.09"),
])
def test_magnitudes_no_robot_has_are_refused_with_the_element(field, value, reason):
    assert sm.read_urdf(_ARM.format(**_SANE)).robot.nl == 1
    with pytest.raises(sm.UrdfError, match=reason) as caught:
        sm.read_urdf(_ARM.format(**{**_SANE, field: value}))
    assert caught.value.line == 1 and caught.value.element.startswith("<")


def test_a_huge_finite_length_in_a_joint_is_refused():
    text = ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute">'
            '<parent link="a"/><child link="b"/><origin xyz="1e200 0 0"/><axis xyz="0 0 1"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>')
    with pytest.raises(sm.UrdfError, match='<joint name="j"> <origin>.*1e200 is more than'):
        sm.read_urdf(text)
    assert MAX_LENGTH == 1e6
