"""Elementary functions for formulas written once for numpy and CasADi.

Component and constraint formulas take a ``xp`` namespace so the same code
evaluates numbers (numpy, the default) or builds CasADi expressions
(:data:`CASADI`, created lazily so ``optim`` imports without CasADi).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

__all__ = ["NUMPY", "casadi_namespace"]

#: numpy elementary functions.
NUMPY = SimpleNamespace(sin=np.sin, cos=np.cos, tan=np.tan, acos=np.arccos, asin=np.arcsin,
                        sqrt=np.sqrt, cbrt=np.cbrt)


def casadi_namespace() -> SimpleNamespace:
    """The same functions from CasADi (imported on first use)."""
    import casadi as ca

    return SimpleNamespace(sin=ca.sin, cos=ca.cos, tan=ca.tan, acos=ca.acos, asin=ca.asin,
                           sqrt=ca.sqrt, cbrt=lambda x: x ** (1.0 / 3.0))
