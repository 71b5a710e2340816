"""Check symoro's dynamic models of the RX-90 against Pinocchio (``pip install pin``).

Run: ``python examples/compare_pinocchio.py``.  The Pinocchio twin of an MDH robot is built
here from the table itself: frame j is a revolute (prismatic) joint about (along) its z axis,
placed by ``Rot(z,γ) Trans(z,b) Rot(x,α) Trans(x,d)`` and the constant part of
``Rot(z,θ) Trans(z,r)``; SYMORO's inertia about Oj becomes Pinocchio's inertia about the
centre of mass, ``I_c = I_O − M (|c|² I − c cᵀ)`` with ``c = MS / M``; the rotor inertias are
Pinocchio's ``armature``.  Friction (``FS sign(q̇) + FV q̇``) is Pinocchio-free, so it is
added to (removed from) Pinocchio's torques.
"""

from __future__ import annotations

import numpy as np

import symoro as sm


def _rz(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def _rx(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def _tz(x: float) -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = x
    return T


def _tx(x: float) -> np.ndarray:
    T = np.eye(4)
    T[0, 3] = x
    return T


def pinocchio_twin(robot: sm.Robot):
    """The Pinocchio model of a serial or tree robot with numeric parameters (no σ = 2)."""
    import pinocchio as pin

    model = pin.Model()
    model.gravity = pin.Motion(np.array([float(g) for g in robot.G]), np.zeros(3))
    ids = {0: 0}
    for j in robot.moving_joints:
        f = robot.frame(j)
        q = f.q
        offset = {q: 0}
        T = (_rz(float(f.gamma)) @ _tz(float(f.b)) @ _rx(float(f.alpha)) @ _tx(float(f.d))
             @ _rz(float(f.theta.xreplace(offset))) @ _tz(float(f.r.xreplace(offset))))
        joint = pin.JointModelRZ() if f.sigma == 0 else pin.JointModelPZ()
        ids[j] = model.addJoint(ids[f.ant], joint, pin.SE3(T[:3, :3].copy(), T[:3, 3].copy()),
                                f"joint{j}")
        link = robot.link(j)
        mass = float(link.M)
        com = np.array([float(link.MX), float(link.MY), float(link.MZ)]) / mass
        inertia = np.array(link.inertia.evalf(), dtype=float)
        inertia -= mass * (com @ com * np.eye(3) - np.outer(com, com))
        model.appendBodyToJoint(ids[j], pin.Inertia(mass, com, inertia), pin.SE3.Identity())
    model.armature = np.array([float(robot.link(j).IA) for j in robot.moving_joints])
    return model


def main() -> float:
    import pinocchio as pin

    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    numeric = robot.subs(values)
    for j in range(1, 7):  # no external wrench: Pinocchio's fext would be the opposite
        numeric = numeric.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    model = pinocchio_twin(numeric)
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
