"""Check symoro's dynamic models of the RX-90 against Pinocchio (``pip install pin``).

Run: ``python examples/compare_pinocchio.py``.  The Pinocchio twin of the MDH table comes from
:func:`symoro.interop.pinocchio.to_pinocchio` (rotor inertias as Pinocchio's ``armature``);
friction (``FS sign(q̇) + FV q̇``) is not in Pinocchio's model, so it is added to (removed
from) Pinocchio's torques.
"""

from __future__ import annotations

import numpy as np

import symoro as sm
from symoro.interop.pinocchio import to_pinocchio


def main() -> float:
    import pinocchio as pin

    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    numeric = robot.subs(values)
    for j in range(1, 7):  # no external wrench: Pinocchio's fext would be the opposite
        numeric = numeric.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    model = to_pinocchio(numeric).model
    data = model.createData()
    FS = np.array([float(numeric.link(j).FS) for j in range(1, 7)])
    FV = np.array([float(numeric.link(j).FV) for j in range(1, 7)])
    idm, inm, ddm = sm.idm(numeric), sm.inertia_matrix(numeric), sm.ddm(numeric)
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(5):
        q, qd, qdd, gam = (rng.uniform(-2, 2, 6) for _ in range(4))
        state = {f"th{j}": q[j - 1] for j in range(1, 7)}
        state |= {f"QP{j}": qd[j - 1] for j in range(1, 7)}
        state |= {f"QDP{j}": qdd[j - 1] for j in range(1, 7)}
        state |= {f"GAM{j}": gam[j - 1] for j in range(1, 7)}
        friction = FS * np.sign(qd) + FV * qd
        checks = [
            (idm.numeric({s.name: state[s.name] for s in idm.inputs})[:, 0],
             pin.rnea(model, data, q, qd, qdd) + friction),
            (inm.numeric({s.name: state[s.name] for s in inm.inputs}),
             np.triu(pin.crba(model, data, q)) + np.triu(pin.crba(model, data, q), 1).T),
            (ddm.numeric({s.name: state[s.name] for s in ddm.inputs})[:, 0],
             pin.aba(model, data, q, qd, gam - friction)),
        ]
        for ours, theirs in checks:
            worst = max(worst, float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs))))
    print(f"RX-90 with its numeric set, 5 random states: IDM = rnea + friction, A = crba, "
          f"DDM = aba (armature = IA) to a relative {worst:.1e}")
    assert worst < 1e-9
    return worst


if __name__ == "__main__":
    main()
