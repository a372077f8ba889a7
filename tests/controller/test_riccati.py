"""The warm-started Riccati solve (components/controller/sdre.py) against scipy's solve_continuous_are."""

import numpy as np
import pytest
from scipy.linalg import solve_continuous_are

from auv_cosim.components.controller import AuvController, ControllerInputs, ControllerParameters
from auv_cosim.components.controller.care_kernels import PRODUCT, RESIDUAL
from auv_cosim.components.controller.sdre import SdreSolver
from auv_cosim.components.controller.study import Case, case_run

TOLERANCE = 1e-9   # relative, max norm: the bound


def scipy_P(A, B, Q, R):
    return solve_continuous_are(np.array(A), np.array(B).reshape(-1, 1), np.diag(Q), np.array([[R]]))


def relative_error(solver, solution, reference):
    return np.abs(np.array(solver._full(solution.P)) - reference).max() / np.abs(reference).max()


@pytest.mark.parametrize("n", [2, 3, 4])
def test_the_written_out_kernels_compute_the_care_residual_and_the_product(n):
    rng = np.random.default_rng(n)
    A, b, Q, r = rng.normal(size=(n, n)), rng.normal(size=n), rng.uniform(0.1, 2.0, n), 0.7
    P = rng.normal(size=(n, n))
    P = P + P.T
    upper = np.triu_indices(n)
    residual = A.T @ P + P @ A - r * np.outer(P @ b, P @ b) + np.diag(Q)   # eq. (3.54)
    found = RESIDUAL[n](A.tolist(), b.tolist(), tuple(P[upper]), tuple(Q), r)
    np.testing.assert_allclose(found, residual[upper], rtol=1e-13, atol=1e-13 * np.abs(residual).max())
    m = n * (n + 1) // 2
    M, x = rng.normal(size=(m, m)), rng.normal(size=m)
    np.testing.assert_allclose(PRODUCT[n](M.tolist(), x.tolist()), M @ x, rtol=1e-13, atol=1e-13 * np.abs(M).max())


def test_the_solver_names_the_state_counts_it_solves_for():
    with pytest.raises(ValueError, match="2 to 4 states, got Q = \\(1.0, 1.0, 1.0, 1.0, 1.0\\)"):
        SdreSolver((1.0,) * 5, 1.0)


def random_walk(n, controllable, seed, steps=150):
    """(A, B) drifting by 0.5 % of their size per step; ``controllable=False`` keeps a stable mode B cannot reach."""
    rng = np.random.default_rng(seed)
    T = rng.normal(size=(n, n)) + 2.0 * np.eye(n)     # a basis that hides the uncontrollable mode
    A, B = rng.normal(size=(n, n)), rng.normal(size=n)
    for _ in range(steps):
        A = A + 0.005 * rng.normal(size=(n, n))
        B = B + 0.005 * rng.normal(size=n)
        if controllable:
            yield A.tolist(), B.tolist()
        else:
            blocks = A.copy()
            blocks[-1, :] = 0.0
            blocks[-1, -1] = -0.5                      # stable, and unreachable: B's last entry is 0
            reach = B.copy()
            reach[-1] = 0.0
            yield (T @ blocks @ np.linalg.inv(T)).tolist(), (T @ reach).tolist()


@pytest.mark.parametrize("n", [2, 3, 4])
@pytest.mark.parametrize("controllable", [True, False])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_warm_started_solve_matches_scipy_on_random_stabilizable_systems(n, controllable, seed):
    Q, R = tuple(np.random.default_rng(100 + seed).uniform(0.1, 2.0, n)), 0.5
    solver = SdreSolver(Q, R)
    warm, fast = None, 0
    for A, B in random_walk(n, controllable, seed):
        solution = solver.solve(A, B, warm)
        assert solution.ok
        assert relative_error(solver, solution, scipy_P(A, B, Q, R)) < TOLERANCE
        fast += not solution.scipy
        warm = solution
    # of 150 steps, most take the fast path (the worst walk here, 4 states with cond(P) ~ 1e5: 2 in 3)
    assert fast > 75


def test_a_warm_start_that_does_not_stabilize_still_gives_the_stabilizing_solution():
    Q, R = (1.0, 1.0, 1.0), 1.0
    A = [[-1.0, 0.5, 0.0], [0.0, -2.0, 1.0], [0.2, 0.0, -0.5]]
    B = [0.0, 0.0, 1.0]
    solver = SdreSolver(Q, R)
    warm = solver.solve(A, B)
    flipped = (-np.array(A) + 2.0 * np.eye(3)).tolist()   # unstable: the old gain no longer stabilizes it
    solution = solver.solve(flipped, B, warm)
    assert solution.ok
    assert relative_error(solver, solution, scipy_P(flipped, B, Q, R)) < TOLERANCE
    closed = np.array(flipped) - np.outer(B, solution.K)
    assert np.linalg.eigvals(closed).real.max() < 0.0


@pytest.mark.parametrize("subsystem", ["heading", "depth"])
def test_every_riccati_solution_of_a_case_study_run_matches_scipy(subsystem, monkeypatch):
    solved = []
    plain = SdreSolver.solve

    def recording(self, A, B, warm=None):
        solution = plain(self, A, B, warm)
        solved.append((self, A, B, solution))
        return solution

    monkeypatch.setattr(SdreSolver, "solve", recording)
    case_run(Case(subsystem, "sdre_hosmc", noise=True), T=30.0)
    assert len(solved) > 1200                      # both fin loops, every step
    for solver, A, B, solution in solved:
        assert solution.ok
        assert relative_error(solver, solution, scipy_P(A, B, solver._Q, 1.0 / solver._R_inv)) < TOLERANCE
    assert sum(solution.scipy for *_, solution in solved) == 2     # the first solve of each loop


def test_outputs_at_other_inputs_between_steps_do_not_change_the_run():
    p = ControllerParameters(heading_law="sdre", depth_law="sdre_hosmc")
    inputs = [ControllerInputs(u=1.3, v=0.02 * np.sin(k), w=0.01, q=0.005, r=0.01 * k, theta=0.02, psi=0.05 * k,
                               z=0.2 * k, psi_d=1.0, z_d=10.0, u_d=1.3) for k in range(20)]
    clean, probed = AuvController(p), AuvController(p)
    for k, x in enumerate(inputs):
        expected = clean.outputs(x)
        clean.advance(0.05 * k, 0.05, x)
        probed.outputs(inputs[-1 - k])             # a master probing other inputs first
        assert probed.outputs(x) == expected
        probed.outputs(inputs[0])
        probed.advance(0.05 * k, 0.05, x)
    assert probed.state() == clean.state()

