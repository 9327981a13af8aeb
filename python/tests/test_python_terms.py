"""Penalty terms written in Python: one that binds (a ceiling over every body vertex) is held
on dense samples of the planned trajectory and passes the gradient checker; a wrong gradient
fails it; a term on the angular jerk (the attitude map's third order) is checked too; a term
that raises, returns NaN or asks for an unknown field stops with an InputError naming it, never
a crash.
"""
import os

import numpy as np
import pytest

import omnitraj

SOURCE = os.environ.get("OMNITRAJ_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLES = os.path.join(SOURCE, "examples")


class Ceiling(omnitraj.Penalty):
    """Every body vertex below z = max (the cube of the excess, summed over the vertices)"""
    needs = ("attitude",)
    unit = "m"

    def __init__(self, params, context):
        super().__init__(params, context)
        self.top = params["max"]
        self.shape = context.shape  # N x 3, body frame

    def heights(self, s):
        return s.p[2] + self.shape @ s.R[2, :]

    def evaluate(self, s):
        over = np.maximum(self.heights(s) - self.top, 0.0)
        f = float(np.sum(over ** 3))
        if f == 0.0:
            return 0.0, {}
        w = 3.0 * over ** 2
        d_r = np.zeros((3, 3))
        d_r[2, :] = w @ self.shape
        return f, {"p": np.array([0.0, 0.0, w.sum()]), "R": d_r}

    def violation(self, s):
        return float(np.max(self.heights(s)) - self.top)


class CeilingConstraints(Ceiling):
    """The ceiling with residuals: one per vertex, its height above the ceiling"""

    def residual_count(self, polytope):
        return len(self.shape)

    def residuals(self, s):
        rows = []
        for v in self.shape:
            d_r = np.zeros((3, 3))
            d_r[2, :] = v
            rows.append({"p": np.array([0.0, 0.0, 1.0]), "R": d_r})
        return self.heights(s) - self.top, rows


class WrongConstraints(CeilingConstraints):
    """Residual rows with the rotation part left out"""

    def residuals(self, s):
        r, rows = super().residuals(s)
        return r, [{"p": row["p"]} for row in rows]


class WrongCeiling(Ceiling):
    """The ceiling with its position gradient doubled"""

    def evaluate(self, s):
        f, g = super().evaluate(s)
        if "p" in g:
            g["p"] = 2.0 * g["p"]
        return f, g


class Raises(Ceiling):
    """A term that fails part way"""

    def evaluate(self, s):
        if s.t > 1.0:
            raise ValueError("no ceiling above t = 1")
        return super().evaluate(s)


class NotANumber(Ceiling):
    """A term whose value is NaN"""

    def evaluate(self, s):
        return float("nan"), {}


class UnknownNeed(Ceiling):
    """A term that asks for a field nobody computes"""
    needs = ("attitude", "temperature")


class AngularJerk(omnitraj.Penalty):
    """|omega''| <= max: a term on the attitude map's third order"""
    needs = ("angular_jerk",)
    unit = "rad/s^3"

    def __init__(self, params, context):
        super().__init__(params, context)
        self.max = params["max"]

    def evaluate(self, s):
        over = float(s.omega_ddot @ s.omega_ddot) - self.max ** 2
        if over <= 0.0:
            return 0.0, {}
        return over ** 3, {"omega_ddot": 6.0 * over ** 2 * s.omega_ddot}

    def violation(self, s):
        return float(np.linalg.norm(s.omega_ddot)) - self.max


for name, cls in [("ceiling", Ceiling), ("wrong_ceiling", WrongCeiling),
                  ("ceiling_constraints", CeilingConstraints),
                  ("wrong_constraints", WrongConstraints),
                  ("raising_ceiling", Raises), ("nan_term", NotANumber),
                  ("unknown_need", UnknownNeed), ("angular_jerk_limit", AngularJerk)]:
    if name not in {e["name"] for e in omnitraj.penalties()}:
        omnitraj.register_penalty(name, cls)


def highest_vertex(problem, result, samples=2000):
    """max over dense samples of every vertex's z: our own check, not the planner's"""
    traj = result.trajectory
    s = traj.sample(np.linspace(0.0, traj.duration, samples))
    top = -np.inf
    for p, q in zip(s["position"], s["attitude"]):
        w, x, y, z = q
        row = np.array([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)])
        top = max(top, float(np.max(p[2] + problem.shape @ row)))
    return top


def test_a_python_term_is_held_and_passes_the_checker():
    # Held out: tilted_slot was not used to write the term.
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "tilted_slot.json"))
    free = omnitraj.plan(problem)
    ceiling = highest_vertex(problem, free) - 0.05  # 5 cm below where the body went
    problem.add_term("ceiling", 1e4, max=ceiling)
    result = omnitraj.plan(problem)
    assert result.verified, result.message
    assert result.violations["ceiling"]["ok"]
    assert result.cost["ceiling"] >= 0.0
    assert highest_vertex(problem, result) <= ceiling + 0.01  # within the check's 1 cm
    report = omnitraj.check(problem, along=16, random=16)
    assert report["ok"], report
    assert report["terms"]["ceiling"]["exercised"]


def test_a_term_on_the_angular_jerk_passes_the_checker_and_plans():
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "slot.json"))
    problem.add_term("angular_jerk_limit", 1e3, max=0.05)
    report = omnitraj.check(problem, along=16, random=16)
    assert report["ok"], report
    assert report["terms"]["angular_jerk_limit"]["exercised"]
    result = omnitraj.plan(problem)
    assert "angular_jerk_limit" in result.violations


def test_a_wrong_gradient_fails_the_checker():
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "slot.json"))
    problem.add_term("wrong_ceiling", 1e4, max=1.5)
    report = omnitraj.check(problem, along=16, random=16)
    assert not report["ok"]
    assert not report["terms"]["wrong_ceiling"]["ok"]
    assert report["terms"]["corridor"]["ok"]


@pytest.mark.parametrize("term,words", [("raising_ceiling", "raised ValueError"),
                                        ("nan_term", "returned the value nan")])
def test_a_failing_term_stops_the_solve_with_its_error(term, words):
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "slot.json"))
    problem.add_term(term, 1.0, max=1.0)
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.plan(problem)
    assert e.value.field == "penalty " + term
    assert words in str(e.value), str(e.value)


def test_bad_terms_and_registrations_are_input_errors():
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "slot.json"))
    problem.add_term("unknown_need", 1.0, max=1.0)
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.plan(problem)
    assert "temperature" in str(e.value)
    with pytest.raises(omnitraj.InputError):
        omnitraj.register_penalty("ceiling", Ceiling)  # taken
    with pytest.raises(TypeError):
        omnitraj.register_penalty("not_a_term", dict)

    class Unfinished(omnitraj.Penalty):
        def evaluate(self, s):
            return 0.0, {}

    with pytest.raises(TypeError) as e:
        omnitraj.register_penalty("unfinished", Unfinished)  # no violation()
    assert "violation" in str(e.value)
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "slot.json"))
    problem.add_term("ceiling", 1.0)  # "max" missing: the constructor's KeyError
    with pytest.raises(omnitraj.InputError) as e:
        omnitraj.plan(problem)
    assert "could not be made" in str(e.value) and "max" in str(e.value)


def test_residuals_are_checked_and_used_by_the_constrained_form():
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "slot.json"))
    problem.add_term("ceiling_constraints", 1e4, max=1.9)
    report = omnitraj.check(problem, along=8, random=8)
    assert report["ok"], report
    problem.remove_term("ceiling_constraints")
    problem.add_term("wrong_constraints", 1e4, max=1.9)
    report = omnitraj.check(problem, along=8, random=8)
    assert not report["terms"]["wrong_constraints"]["ok"]
    # The hard-constrained form takes the term as constraints: a ceiling held by SLSQP (two
    # pieces per polytope and 4 samples per piece keep the dense solve to a second or two).
    if "nlopt_slsqp_constrained" not in {e["name"] for e in omnitraj.solvers()}:
        pytest.skip("the solver nlopt_slsqp_constrained is not built in")
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "slot.json"))
    problem.set(min_pieces_per_polytope=2, piece_length=5.0)
    free = omnitraj.plan(problem)
    ceiling = highest_vertex(problem, free) - 0.05
    problem.add_term("ceiling_constraints", 1e4, max=ceiling)
    problem.set(samples_per_piece=4, time_limit=60)
    result = omnitraj.plan(problem, solver="nlopt_slsqp_constrained")
    assert result.solver == "nlopt_slsqp_constrained"
    assert result.verified, result.message
    assert result.violations["ceiling_constraints"]["max_violation"] <= 0.01, result.message
    assert highest_vertex(problem, result) <= ceiling + 0.01


def test_a_python_term_on_several_threads_gives_the_same_trajectory():
    # settings.threads calls the terms from the pool's threads; a Python term takes the GIL
    # for each call, so the plan neither deadlocks nor changes.
    problem = omnitraj.Problem.from_file(os.path.join(EXAMPLES, "tilted_slot.json"))
    free = omnitraj.plan(problem)
    problem.add_term("ceiling", 1e4, max=highest_vertex(problem, free) - 0.05)
    problem.set(time_limit=600)
    one = omnitraj.plan(problem)
    problem.set(threads=2)
    two = omnitraj.plan(problem)
    assert problem.settings["threads"] == 2
    assert two.iterations == one.iterations
    t = np.linspace(0.0, one.trajectory.duration, 200)
    assert np.array_equal(one.trajectory.sample(t)["position"], two.trajectory.sample(t)["position"])
