"""mdof: equations of motion of planar lumped systems, derived twice and proven to agree.

The engine has one module per concept:

* the description — :mod:`mdof.model` (the data: :class:`Model`, bodies, points),
  :mod:`mdof.kinematics` (positions, time derivatives, the state of rest), :mod:`mdof.reader`
  (YAML or a mapping → :class:`Model`), :mod:`mdof.expression` (the whitelist expression reader),
  :mod:`mdof.errors`;
* what acts on the bodies — :mod:`mdof.joints` (one module per joint kind, found by its name),
  :mod:`mdof.elements` (springs, dampers), :mod:`mdof.loads` (forces, moments),
  :mod:`mdof.forces` (the :class:`~mdof.forces.Force` record of a free-body diagram);
* the routes — :mod:`mdof.routes` (their base and the ``EquationsOfMotion`` protocol),
  :mod:`mdof.fbd` (free-body diagrams, Newton–Euler), :mod:`mdof.lagrange` (Lagrange's
  equations);
* the checks — :mod:`mdof.compare` (their agreement), :mod:`mdof.printed` (printed versus
  derived), :mod:`mdof.numeric` (random points), :mod:`mdof.zero` (exact zero tests);
* the analysis — :mod:`mdof.linear` (linearisation, frequencies and modes, closed-form
  responses), :mod:`mdof.simulate` (time integration), :mod:`mdof.influence` (stiffness and
  flexibility influence coefficients); :mod:`mdof.cli` the command line.

:func:`derive` runs them all on one model.

Example (paths from the project root)::

    >>> import mdof
    >>> d = mdof.derive("derivations/systems/sistema_1.yaml")
    >>> d.agreement.holds, d.nonlinear
    (True, False)
    >>> d.linear.M
    Matrix([
    [m, 0, 0],
    [0, m, 0],
    [0, 0, m]])
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from .compare import Agreement, MethodsDisagree, agree, compare
from .fbd import FreeBodyMethod
from .lagrange import LagrangeMethod
from .linear import LinearSystem, check_symmetric, linearize
from .model import Model, ModelError, load_model, model_from_dict

__all__ = ["Derivation", "derive", "Model", "ModelError", "load_model", "model_from_dict",
           "FreeBodyMethod", "LagrangeMethod", "Agreement", "MethodsDisagree", "agree", "compare",
           "LinearSystem", "linearize"]


@dataclass
class Derivation:
    """Everything the engine derives for one model."""
    model: Model
    fbd: FreeBodyMethod
    lagrange: LagrangeMethod
    agreement: Agreement
    linear: LinearSystem          # from the Lagrange route (symmetric M, C, K)
    linear_fbd: LinearSystem      # from the free-body route

    @property
    def nonlinear(self) -> bool:
        lin = self.linear
        M, f = self.lagrange.mass_matrix, self.lagrange.forcing
        q, qd = self.model.q, self.model.qd
        linear_f = lin.F + (-(lin.K * sp.Matrix(q)) - lin.C * sp.Matrix(qd))
        return M != lin.M or any(sp.expand(f[i] - linear_f[i]) != 0 for i in range(len(q)))


def derive(source: str | Path | Model, exact: bool = True) -> Derivation:
    """Load (if needed), derive by both routes, compare and linearise.

    Raises :class:`ModelError` on bad input; the agreement is returned, not raised
    (``derivation.agreement.holds``).
    """
    model = source if isinstance(source, Model) else load_model(source)
    fbd, lag = FreeBodyMethod(model), LagrangeMethod(model)
    lin = linearize(model, lag)
    check_symmetric(model, lin)
    agreement = compare(fbd, lag, exact=exact)
    return Derivation(model, fbd, lag, agreement, lin, linearize(model, fbd))
