"""Integrators of the equations of motion, one module per solver family.

- :mod:`cditm.solvers.rk4`: compiled fixed-step classical Runge-Kutta (default, fast).
- :mod:`cditm.solvers.scipy_ivp`: SciPy's adaptive ``solve_ivp`` methods on the same compiled
  right-hand side (a tolerance-controlled reference).
Both take a :class:`~cditm.solvers.problem.Problem` and return a
:class:`~cditm.solvers.problem.Trajectory` carrying a status and a message.
"""

from cditm.solvers.problem import Problem, Trajectory
from cditm.solvers.rk4 import solve_rk4
from cditm.solvers.scipy_ivp import SCIPY_METHODS, solve_scipy

__all__ = ["SCIPY_METHODS", "Problem", "Trajectory", "solve_rk4", "solve_scipy"]
