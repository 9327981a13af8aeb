"""omnitraj: collision-free 6-DoF trajectory generation for omnidirectional multirotor aerial
vehicles, from Python (docs/python.md).

    import omnitraj
    problem = omnitraj.Problem.from_file("examples/slot.json")
    result = omnitraj.plan(problem, attitude_map="lie_algebra")
    samples = result.trajectory.sample(numpy.linspace(0, result.trajectory.duration, 200))
"""
import abc as _abc
import inspect as _inspect
import json as _json

from ._omnitraj import (  # noqa: F401  (the extension module)
    BoundaryState,
    CorridorError,
    InputError,
    Map,
    PathNotFound,
    PlanResult,
    Problem,
    SampleState,
    Trajectory,
    _register_penalty,
    attitude_maps,
    check,
    corridor,
    load_plugin,
    penalties,
    plan,
    random_map,
    solvers,
)

__all__ = ["BoundaryState", "CorridorError", "InputError", "Map", "PathNotFound", "Penalty",
           "PlanResult", "Problem", "SampleState", "Trajectory", "attitude_maps", "check",
           "corridor", "load_plugin", "penalties", "plan", "problem_from_dict",
           "problem_to_dict", "random_map", "read_rows", "register_penalty", "solvers"]


def read_rows(path):
    """The rows of `omnitraj bench ... --jsonl FILE` (or bench paper / feasibility /
    robustness) as a pandas DataFrame, nested objects flattened ("max_violation.velocity").
    Needs pandas (Debian: python3-pandas)."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError("omnitraj.read_rows needs pandas (Debian: python3-pandas)") from e
    with open(path) as f:
        rows = [_json.loads(line) for line in f if line.strip()]
    return pandas.json_normalize(rows)


class Penalty(_abc.ABC):
    """Base of a penalty term written in Python (docs/python.md, "Terms in Python").

    The planner makes one instance per use in a problem: ``cls(params, context)``, params the
    term's own keys from the problem (a dict), context what a term may know of the problem
    (shape N x 3, mass, inertia, gravity, corridor and shrunk as lists of (A, b), safety_margin).

    needs      which state fields beyond p, v, a it reads: any of "attitude" (q, R),
               "angular_velocity", "angular_acceleration", "jerk", "angular_jerk" (omega_ddot)
    evaluate(state) -> (f, {field: df/dfield})  the integrand f >= 0, 0 where the constraint
               holds, and its gradient for the fields it reads: "p", "v", "a", "j" (3),
               "R" (3 x 3), "omega", "omega_dot", "omega_ddot" (3)
    violation(state) -> float  the worst violation in `unit` (<= 0 when satisfied)
    unit, limit  the violation's unit, and the limit it is judged against as a fraction (0:
               absolute, like the corridor's metres)
    residual_count(polytope), residuals(state) -> (r, [gradient dict of r[k]])  optional: the
               term as constraints r_k <= 0 for the hard-constrained solvers; without them
               those solvers leave the term out
    """
    needs = ()
    unit = ""
    limit = 0.0

    def __init__(self, params, context):
        self.params = params
        self.context = context

    @_abc.abstractmethod
    def evaluate(self, state):
        """(f, {field: df/dfield}) at one sampled state"""

    @_abc.abstractmethod
    def violation(self, state):
        """the worst violation at one sampled state, in `unit` (<= 0 when satisfied)"""

    def residual_count(self, polytope):
        return 0

    def residuals(self, state):
        return (), []


def register_penalty(name, cls, description=None):
    """Registers a Penalty subclass under `name`, for problems ("type": name) and add_term."""
    if not (isinstance(cls, type) and issubclass(cls, Penalty)):
        raise TypeError(f"register_penalty: {cls!r} is not a subclass of omnitraj.Penalty")
    if _inspect.isabstract(cls):
        missing = ", ".join(sorted(cls.__abstractmethods__))
        raise TypeError(f"register_penalty: {cls.__name__} does not define {missing}")
    if description is None:
        description = (cls.__doc__ or f"Python term {cls.__name__}").strip().splitlines()[0]
    _register_penalty(name, cls, description)


def problem_from_dict(document, name="<dict>", base_dir=""):
    """A Problem from a dict shaped like an omnitraj-problem/1 file (numpy arrays allowed)."""
    def plain(value):
        return value.tolist() if hasattr(value, "tolist") else value
    return Problem.from_json(_json.dumps(document, default=plain), name, base_dir)


def problem_to_dict(problem):
    """The problem as a dict shaped like its file (terms made in code are left out)."""
    return _json.loads(problem.to_json())
