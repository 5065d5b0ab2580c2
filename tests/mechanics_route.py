"""A third, independent route for the tests: sympy.physics.mechanics.LagrangesMethod.

It reads only the model's geometry (positions, angles, masses, inertias, element axes,
loads, the bodies a twist joins, a spring's preload) and builds everything else with mechanics'
own objects: ReferenceFrame, Point velocities, Particle, RigidBody, Lagrangian, a force list for
loads and dampers, TorqueActuator for a torsional spring or damper (the twist of two frames), and
for a preloaded spring along a line mechanics' LinearSpring on a LinearPathway, the true length of
the line, of natural length ℓ − P/k: its equations agree with the engine's to first order (the
engine keeps the elongation to second order), so compare such a model linearised.
"""
from __future__ import annotations

import sympy as sp
from sympy.physics import mechanics as me

from mdof.elements import Twist
from mdof.model import Model, t as T_SYMBOL


def lagranges_method(model: Model):
    """(mass_matrix, forcing) from LagrangesMethod, in the engine's plain symbols."""
    q = [me.dynamicsymbols(c.name) for c in model.coordinates]
    to_dyn = {c.q: qi for c, qi in zip(model.coordinates, q)}
    t = me.dynamicsymbols._t
    time = {T_SYMBOL: t}
    inputs = {i.expr: i.function(t) for i in model.inputs}
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)

    def dyn(e):
        return sp.sympify(e).xreplace(inputs).xreplace(to_dyn).xreplace(time)

    def vec(r):
        return dyn(r[0]) * N.x + dyn(r[1]) * N.y

    def located(name, r):
        P = O.locatenew(name, vec(r))
        P.set_vel(N, P.pos_from(O).dt(N))
        return P

    parts = []
    V = 0
    for b in model.bodies:
        P = located(f"G_{b.name}", b.position)
        if b.kind == "rigid":
            B = N.orientnew(f"F_{b.name}", "Axis", [dyn(b.angle), N.z])
            parts.append(me.RigidBody(b.name, P, B, b.mass, (me.inertia(B, 0, 0, b.inertia), P)))
        else:
            parts.append(me.Particle(b.name, P, b.mass))
        if model.gravity is not None:
            V += b.mass * model.gravity * dyn(b.position[1])
    forces = []
    frames = {p.name: p.frame for p in parts if isinstance(p, me.RigidBody)}
    for e in model.elements:
        if isinstance(e.path, Twist):
            # A torsional element as mechanics writes it: a TorqueActuator on body b's frame, the
            # reaction on a's (or on N, the ground); its torque −k δ or −c δ̇ with δ the angle of
            # b from a, from the frames' own angular velocity for the rate.
            a, b = e.path.a, e.path.b
            A, B = frames.get(a, N), frames.get(b, N)
            angle = lambda x: 0 if x is None else dyn(model.body(x).angle - model.at_rest(model.body(x).angle))
            δ = angle(b) - angle(a)
            rate = B.ang_vel_in(A).dot(N.z)
            torque = -e.coefficient * (δ if e.law.matrix == "K" else rate) - e.preload
            forces += me.TorqueActuator(torque, N.z, B, A).to_loads()
            continue
        ra, rb = model.position(e.path.a), model.position(e.path.b)
        d = vec(rb - model.at_rest(rb)) - vec(ra - model.at_rest(ra))
        axis = e.path.axis[0] * N.x + e.path.axis[1] * N.y
        δ = d.dot(axis)
        if e.law.matrix == "K" and e.preload != 0:
            # The real spring: force k (ℓ − ℓ₀) along the line between its ends as they move.
            ℓ = e.path.length(model)
            assert ℓ != 0, "a preloaded spring whose ends coincide has no line to turn"
            Pa, Pb = located(f"a_{e.name}", ra), located(f"b_{e.name}", rb)
            spring = me.LinearSpring(e.coefficient, me.LinearPathway(Pa, Pb),
                                     equilibrium_length=ℓ - e.preload / e.coefficient)
            forces += spring.to_loads()
        elif e.law.matrix == "K":
            V += e.coefficient * δ ** 2 / 2
        else:  # the damper force −c δ̇ along the axis on b, its opposite on a
            Pa, Pb = located(f"a_{e.name}", ra), located(f"b_{e.name}", rb)
            forces += [(Pb, -e.coefficient * δ.diff(t) * axis), (Pa, e.coefficient * δ.diff(t) * axis)]
    for load in model.loads:
        if load.kind == "force":
            P = located(f"L_{load.name}", model.position(load.point))
            forces.append((P, dyn(load.magnitude) * (load.direction[0] * N.x + load.direction[1] * N.y)))
        else:
            body = next(p for p in parts if p.name == load.body)
            forces.append((body.frame, dyn(load.magnitude) * N.z))
    L = me.Lagrangian(N, *parts) - V
    lm = me.LagrangesMethod(L, q, forcelist=forces or None, frame=N)
    lm.form_lagranges_equations()
    back = {}
    for c, qi in zip(model.coordinates, q):
        back[qi.diff(t, 2)] = c.qdd
        back[qi.diff(t)] = c.qd
    for c, qi in zip(model.coordinates, q):
        back[qi] = c.q
    back.update({v: k for k, v in inputs.items()})
    undo = lambda e: e.xreplace({k: v for k, v in back.items() if isinstance(k, sp.Derivative)}).xreplace(
        {k: v for k, v in back.items() if not isinstance(k, sp.Derivative)}).xreplace({t: T_SYMBOL})
    return lm.mass_matrix.applyfunc(undo), lm.forcing.applyfunc(undo)
