"""The sample robots shipped with symoro, as ``.par`` files with a numeric parameter set each.

=============  =================================================================  ===========
name           robot                                                              source
=============  =================================================================  ===========
``rx90``       Stäubli RX-90, 6R with a spherical wrist (the default)             table 1.2
``stanford``   Stanford manipulator, RRP arm and spherical wrist                  table 1.1
``sr400``      SR400: 8 links, 9 joints, one parallelogram loop, 10 frames        table 1.3
``akr3000``    AKR-3000: 10 links, 12 joints, two loops, prismatic actuators      table 1.4
``planar2r``   planar 2R arm in a vertical plane (gravity along y0)               —
``highspeed``  two-axis high-speed machine with lumped flexibility (η = 1)        table 1.5
``mobile``     planar wheeled mobile robot: body = mobile link 0, four wheels     table 1.6
``satellite``  floating base: a satellite carrying a 2R arm                       paper §IV-D
``biped``      floating base: a trunk and two legs of three joints (a tree)        paper §IV-D
``mobilearm``  differential-drive mobile base with a castor, carrying a 2R arm      paper §IV-E
=============  =================================================================  ===========

Tables are those of the SYMORO+ user's guide, §1.7; each file's comments say how it follows
its table (and where it corrects it).  Every parameter is symbolic (``D3``, ``XX1``, ``K2``…);
:func:`values` gives a physically consistent numeric set (inertia about the centre of mass
positive definite, principal moments obeying the triangle inequalities) for the notebooks:
``robot.subs(values(name))`` leaves only the joint variables, the joint velocities,
accelerations and torques, and the base motion of a floating or mobile robot.

Examples
--------
>>> from symoro import robots
>>> robots.names()[:4]
['rx90', 'stanford', 'sr400', 'akr3000']
>>> robot = robots.load("sr400")
>>> robot.nl, robot.nj, robot.nf, robot.loops
(8, 9, 10, ((9, 10),))
>>> robots.values("rx90")["D3"]
0.45
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

from symoro.io.par import load_par
from symoro.robot import Robot

__all__ = ["load", "names", "values", "path"]

#: The samples, in the order of the table above.
_NAMES = ("rx90", "stanford", "sr400", "akr3000", "planar2r", "highspeed", "mobile",
          "satellite", "biped", "mobilearm")


def names() -> list[str]:
    """The names of the sample robots, default (``rx90``) first.

    Examples
    --------
    >>> from symoro import robots
    >>> robots.names()[:3]
    ['rx90', 'stanford', 'sr400']
    """
    return list(_NAMES)


def _canonical(name: str) -> str:
    key = str(name).lower().replace("-", "").replace("_", "")
    if key not in _NAMES:
        raise ValueError(f"unknown sample robot {name!r}: expected one of "
                         f"{', '.join(_NAMES)}")
    return key


def path(name: str = "rx90") -> Path:
    """The ``.par`` file of a sample robot (a file inside the installed package).

    >>> path("rx90").name
    'rx90.par'

    Examples
    --------
    >>> from symoro import robots
    >>> robots.path("rx90").name
    'rx90.par'
    """
    return Path(str(resources.files(__name__).joinpath(f"{_canonical(name)}.par")))


def load(name: str = "rx90") -> Robot:
    """Read a sample robot (names are case-insensitive; ``"RX-90"`` works too).

    >>> load()
    <Robot 'RX90': simple, NL=6, NJ=6, NF=6>
    >>> load("mobile").link(0).M
    M0

    Examples
    --------
    >>> from symoro import robots
    >>> robots.load("rx90").nj
    6
    """
    return load_par(path(name))


def values(name: str = "rx90") -> dict[str, float]:
    """A numeric parameter set for a sample robot, by symbol name (SI units).

    Covers every symbol of the file except the joint variables, ``QPj``, ``QDPj``,
    ``GAMj`` and the base velocity and acceleration; external forces are zero.

    >>> robot = load("planar2r").subs(values("planar2r"))
    >>> robot.frame(2).d, robot.G
    (0.500000000000000, (0, -9.81000000000000, 0))

    Examples
    --------
    >>> from symoro import robots
    >>> sorted(robots.values("planar2r"))[:3]
    ['CX1', 'CX2', 'CY1']
    """
    text = resources.files(__name__).joinpath(f"{_canonical(name)}.json").read_text(
        encoding="utf-8")
    return {key: float(value) for key, value in json.loads(text).items()}
