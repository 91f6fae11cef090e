"""The ideal LIP's capture limit against an independent numerical integration of the LIP.

The closed form (:mod:`wbc.campaign.lip_limit`) uses the exponential solution of the ICP
dynamics and Minkowski sums of the support polygons. Here instead:

* the LIP :math:`\\ddot x = \\omega^2 (x - p) + F/m` is integrated with ``solve_ivp``, and the
  ICP at the deadline is checked against the closed form for random COPs and pushes;
* its response to unit inputs (initial ICP, COP before and after lift-off, push force) is
  integrated numerically; with those coefficients, capture is a linear feasibility problem over
  convex combinations of the polygons' vertices (``linprog``): at 1.02 J_LIP no case (in place,
  any support foot and lift-off time) is feasible; at 0.98 J_LIP one is, and its witness (COPs,
  landing offset) integrated with ``solve_ivp`` puts the ICP inside the new support polygon.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import get_robot
from scipy.integrate import solve_ivp
from scipy.optimize import linprog

from wbc.balance.polygon import ConvexPolygon
from wbc.campaign.lip_limit import LipProblem, capture_impulse, capture_region, lip_problem
from wbc.config.scenario import load_scenario
from wbc.model.robot import load_robot

TASKS = Path(__file__).resolve().parents[2] / "tasks"
DIRECTIONS = [0.0, math.pi / 4, math.pi / 2, 5 * math.pi / 4, 1.75 * math.pi]


@pytest.fixture(scope="module")
def problem() -> LipProblem:
    robot = get_robot("exo12")
    return lip_problem(robot, load_scenario(TASKS / "exo12_alpha_split.yaml"), 0.1)


def _integrate(problem: LipProblem, x0, segments, t_end, force):
    """ICP at ``t_end`` of the 2-D LIP from rest at ``x0``; ``segments``: [(t_start, p)], push
    ``force`` (2,) [N] on [0, T]. Integrated piece by piece between the input's breakpoints."""
    w, m, T = problem.omega, problem.mass, problem.push_duration
    marks = sorted({0.0, T, t_end, *(t for t, _ in segments)})
    marks = [t for t in marks if t <= t_end]
    y = np.array([*x0, 0.0, 0.0])
    for a, b in itertools.pairwise(marks):
        p = next(pp for t, pp in reversed(segments) if t <= a + 1e-12)
        f = force if a < T - 1e-12 else np.zeros(2)

        def rhs(_t, s, p=p, f=f):
            return np.array([s[2], s[3], *(w * w * (s[:2] - p) + f / m)])

        y = solve_ivp(rhs, (a, b), y, rtol=1e-11, atol=1e-12).y[:, -1]
    return y[:2] + y[2:] / w


def test_closed_form_icp_matches_integration(problem: LipProblem) -> None:
    rng = np.random.default_rng(1)
    w, m, T = problem.omega, problem.mass, problem.push_duration
    for _ in range(5):
        p, F, x0 = rng.normal(0, 0.1, 2), rng.normal(0, 300, 2), rng.normal(0, 0.02, 2)
        closed = p + (x0 - p) * math.exp(w * T) + F / (m * w * w) * (math.exp(w * T) - 1)
        numeric = _integrate(problem, x0, [(0.0, p)], T, F)
        np.testing.assert_allclose(closed, numeric, atol=1e-8)


def _coefficients(problem: LipProblem, t_lift: float | None, t_end: float):
    """Scalars (a, b1, b2, g) with ICP(t_end) = a ξ0 + b1 p1 + b2 p2 + g J u, from the
    integrated responses to unit inputs (1-D: the LIP's axes are decoupled)."""
    e = np.array([1.0, 0.0])
    zero = np.zeros(2)
    seg = (
        (lambda p1, p2: [(0.0, p1)])
        if t_lift is None
        else (lambda p1, p2: [(0.0, p1), (t_lift, p2)])
    )
    a = _integrate(problem, e, seg(zero, zero), t_end, zero)[0]
    b1 = _integrate(problem, zero, seg(e, zero), t_end, zero)[0]
    b2 = 0.0 if t_lift is None else _integrate(problem, zero, seg(zero, e), t_end, zero)[0]
    g = _integrate(problem, zero, seg(zero, zero), t_end, e / problem.push_duration)[0]
    return a, b1, b2, g


def _feasible(problem: LipProblem, case, impulse: float, u: np.ndarray, coef):
    """LP: ICP(t_end) = a ξ0 + b1 p1 + b2 p2 + g J u equals a point of the target set, every
    point a convex combination of vertices. Returns the witness or None."""
    a, b1, b2, g = coef
    sp = problem.support_polygon.vertices
    if case is None:  # in place: p1 in SP, ICP(T) = s in SP
        blocks = [(b1, sp), (-1.0, sp)]
        sums = [len(sp), len(sp)]
        free = []
    else:  # p1 in SP, p2 in S_k, ICP = s + y, s in S_k, y = Σ w_i δ_i with Σ w_i <= 1
        sole = problem.soles[case].vertices
        box = problem.step_box(case).vertices
        blocks = [(b1, sp), (b2, sole), (-1.0, sole)]
        sums = [len(sp), len(sole), len(sole)]
        free = [(-1.0, box)]
    columns = [coef_ * v for coef_, v in blocks] + [coef_ * v for coef_, v in free]
    A = np.hstack([c.T for c in columns])  # (2, n)
    rhs = -(a * problem.icp0 + g * impulse * u)
    n = A.shape[1]
    A_eq, b_eq = [A], [rhs]
    start = 0
    for count in sums:
        row = np.zeros(n)
        row[start : start + count] = 1.0
        A_eq.append(row[None, :])
        b_eq.append(np.array([1.0]))
        start += count
    A_ub, b_ub = None, None
    if free:
        row = np.zeros(n)
        row[start:] = 1.0
        A_ub, b_ub = row[None, :], np.array([1.0])
    res = linprog(
        np.zeros(n),
        A_ub=A_ub,
        b_ub=b_ub,
        A_eq=np.vstack(A_eq),
        b_eq=np.concatenate(b_eq),
        bounds=(0, None),
        method="highs",
    )
    if res.status != 0:
        return None
    x, out, start = res.x, [], 0
    for (_, v), count in zip(blocks, sums, strict=True):
        out.append(x[start : start + count] @ v)
        start += count
    if free:
        weights = x[start:]
        out.append((weights, free[0][1]))
    return out


def _cases(problem: LipProblem):
    earliest = max(0.0, problem.t_s - problem.swing_duration)
    yield None, None, problem.push_duration
    for k in (0, 1):
        for extra in problem.lift_grid:
            t_lift = earliest + extra
            yield (
                k,
                t_lift,
                max(t_lift + problem.swing_duration, problem.t_s, problem.push_duration),
            )


@pytest.fixture(scope="module")
def coefficients(problem: LipProblem) -> dict:
    """The integrated unit responses of every case, once for every direction."""
    return {(k, t): _coefficients(problem, t, t_end) for k, t, t_end in _cases(problem)}


@pytest.mark.parametrize("theta", DIRECTIONS)
def test_lip_limit_against_integration(
    problem: LipProblem, coefficients: dict, theta: float
) -> None:
    u = np.array([math.cos(theta), math.sin(theta)])
    limit = capture_impulse(problem, theta)
    assert limit > 0.0
    cases = list(_cases(problem))
    coefs = coefficients
    # Above the limit: no way to capture.
    for k, t_lift, _ in cases:
        assert _feasible(problem, k, 1.02 * limit, u, coefs[(k, t_lift)]) is None, (k, t_lift)
    # Below it: a witness, whose trajectory integrated ends inside the new support polygon.
    for k, t_lift, t_end in cases:
        witness = _feasible(problem, k, 0.98 * limit, u, coefs[(k, t_lift)])
        if witness is None:
            continue
        force = 0.98 * limit * u / problem.push_duration
        if k is None:
            icp = _integrate(problem, problem.icp0, [(0.0, witness[0])], t_end, force)
            target = problem.support_polygon
        else:
            p1, p2, _, (weights, box) = witness
            icp = _integrate(problem, problem.icp0, [(0.0, p1), (t_lift, p2)], t_end, force)
            delta = weights @ box / max(weights.sum(), 1e-12)
            sole = problem.soles[k].vertices
            target = ConvexPolygon.hull(np.vstack([sole, sole + delta]))
        assert target.signed_distance(icp) >= -1e-6
        break
    else:
        pytest.fail(f"no capture found at 0.98 of the limit {limit:.1f} N s")


def test_region_is_symmetric_in_a_mirrored_stance() -> None:
    """A side-by-side stance is mirror-symmetric about the x axis: J(θ) = J(-θ)."""
    robot = load_robot("exo12")
    scenario = load_scenario(TASKS / "exo12_alpha_split.yaml")
    stance = scenario.stance.model_copy(update={"layout": "side_by_side", "stagger": 0.0})
    problem = lip_problem(robot, scenario.model_copy(update={"stance": stance}), 0.1)
    thetas = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    region = capture_region(problem, thetas)
    np.testing.assert_allclose(region[1:], region[1:][::-1], rtol=1e-6)


# --- two steps ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def coarse(problem: LipProblem) -> LipProblem:
    """The same problem on a coarser lift-off grid (0.05 s), to keep the LPs few."""
    return dataclasses.replace(problem, lift_grid=tuple(0.05 * k for k in range(13)))


def _two_step_times(problem: LipProblem, t_lift: float) -> tuple[float, float]:
    t_1 = max(t_lift + problem.swing_duration, problem.t_s)
    return t_1, max(t_1 + max(problem.swing_duration, problem.t_s), problem.push_duration)


def _two_step_witness(problem: LipProblem, k: int, t_lift: float, impulse: float, u: np.ndarray):
    """LP: ICP(t_2) = a ξ0 + b1 p1 + b2 p2 + b3 p3 + g J u with p1 ∈ SP, p2 ∈ S_k, p3 = s3 + δ
    (s3 ∈ S_k, δ ∈ B_k: the landed sole), equal to s + δ + y (s ∈ S_k, y ∈ hull({0} ∪ B_j)).
    Returns (p1, p2, p3, δ, δ2) or None; coefficients from the integrated unit responses."""
    t_1, t_2 = _two_step_times(problem, t_lift)
    e, zero = np.array([1.0, 0.0]), np.zeros(2)

    def seg(p1, p2, p3):
        return [(0.0, p1), (t_lift, p2), (t_1, p3)]

    a = _integrate(problem, e, seg(zero, zero, zero), t_2, zero)[0]
    b1 = _integrate(problem, zero, seg(e, zero, zero), t_2, zero)[0]
    b2 = _integrate(problem, zero, seg(zero, e, zero), t_2, zero)[0]
    b3 = _integrate(problem, zero, seg(zero, zero, e), t_2, zero)[0]
    g = _integrate(problem, zero, seg(zero, zero, zero), t_2, e / problem.push_duration)[0]
    sp = problem.support_polygon.vertices
    sole = problem.soles[k].vertices
    box, box_next = problem.step_box(k).vertices, problem.step_box(1 - k).vertices
    blocks = [(b1, sp), (b2, sole), (b3, sole), (b3 - 1.0, box), (-1.0, sole), (-1.0, box_next)]
    A = np.hstack([(c * v).T for c, v in blocks])
    n = A.shape[1]
    sizes = [len(v) for _, v in blocks]
    starts = np.cumsum([0, *sizes])
    rows_eq, rhs_eq = [A], [-(a * problem.icp0 + g * impulse * u)]
    for i in range(5):  # every weight set but the last sums to 1
        row = np.zeros(n)
        row[starts[i] : starts[i + 1]] = 1.0
        rows_eq.append(row[None, :])
        rhs_eq.append(np.array([1.0]))
    last = np.zeros(n)
    last[starts[5] :] = 1.0
    res = linprog(
        np.zeros(n),
        A_ub=last[None, :],
        b_ub=[1.0],
        A_eq=np.vstack(rows_eq),
        b_eq=np.concatenate(rhs_eq),
        bounds=(0, None),
        method="highs",
    )
    if res.status != 0:
        return None
    x = res.x
    part = [x[starts[i] : starts[i + 1]] @ v for i, (_, v) in enumerate(blocks[:5])]
    p1, p2, s3, delta, _ = part
    weights = x[starts[5] :]
    delta2 = weights @ box_next / max(weights.sum(), 1e-12)
    return p1, p2, s3 + delta, delta, delta2


@pytest.mark.parametrize("theta", [0.0, math.pi / 8, 1.125 * math.pi])
def test_two_step_limit_against_integration(coarse: LipProblem, theta: float) -> None:
    """Where two steps reach farther than one: at 1.02 J_2 no two-step LP (any support foot,
    lift-off time) is feasible, nor in place or one step; at 0.98 J_2 one is, and its COPs and
    landing offsets integrated with ``solve_ivp`` put the ICP inside the final polygon."""
    u = np.array([math.cos(theta), math.sin(theta)])
    one = capture_impulse(coarse, theta, coarse.cases(1))
    two = capture_impulse(coarse, theta, coarse.cases(2))
    assert two > 1.03 * one  # these directions gain from a second step
    earliest = max(0.0, coarse.t_s - coarse.swing_duration)
    lifts = [earliest + extra for extra in coarse.lift_grid]
    for k in (0, 1):
        for t_lift in lifts:
            assert _two_step_witness(coarse, k, t_lift, 1.02 * two, u) is None, (k, t_lift)
    assert capture_impulse(coarse, theta, coarse.cases(1)) < 1.02 * two
    force = 0.98 * two * u / coarse.push_duration
    for k in (0, 1):
        for t_lift in lifts:
            witness = _two_step_witness(coarse, k, t_lift, 0.98 * two, u)
            if witness is None:
                continue
            p1, p2, p3, delta, delta2 = witness
            t_1, t_2 = _two_step_times(coarse, t_lift)
            icp = _integrate(coarse, coarse.icp0, [(0.0, p1), (t_lift, p2), (t_1, p3)], t_2, force)
            landed = coarse.soles[k].vertices + delta
            final = ConvexPolygon.hull(np.vstack([landed, landed + delta2]))
            assert final.signed_distance(icp) >= -1e-6
            assert ConvexPolygon(landed).signed_distance(p3) >= -1e-9  # COP in the landed sole
            return
    pytest.fail(f"no two-step capture found at 0.98 of the limit {two:.1f} N s")


def test_two_steps_never_reach_less_than_one() -> None:
    robot = load_robot("exo12")
    problem = lip_problem(robot, load_scenario(TASKS / "exo12_alpha_split.yaml"), 0.1)
    thetas = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    one, two = capture_region(problem, thetas, 1), capture_region(problem, thetas, 2)
    assert np.all(two >= one - 1e-9)
