"""Python baseline for the certificate benchmark: python-control + cvxpy (CLARABEL solver).

The same LMIs as ftofc's Clarabel search (`CertSearch::Sdp`, SPEC sections 3-4), on the same
problems as `cargo run --release -p ftofc-design-core --example cert_timing` (observer poles
spread over -3..-7, surface poles the first p - 1 of them, rho_max = 0.3, beta_o = 1):

- controller (Theorem 1): max t s.t. I <= P <= kappa I, -(A_t(rho)^T P + P A_t(rho)) >= t I at
  rho = 0 and rho_max, t >= 1e-6;
- observer (Remark 4): the same with A_o + beta_o I, and beta* by a 6-step bisection on it
  (one SDP per step, as a straightforward port would do).

Both in original and in balanced coordinates (scipy.linalg.matrix_balance, as ftofc does).
Timed with time.perf_counter over repeated builds + solves (imports excluded); the median is
printed. No exact re-check is done here (python has no equivalent in these libraries).

Run: python3 ftofc-design/core/benches/python/cert_baseline.py
(needs `pip install cvxpy control`).
"""

import statistics
import time

import control
import cvxpy as cp
import numpy as np
import scipy.linalg

KAPPA = 1e6
T_MIN = 1e-6


def companion_controller(a):
    d = len(a)
    m = np.zeros((d, d))
    for i in range(d - 1):
        m[i, i + 1] = 1.0
    m[d - 1, :] = -np.asarray(a)
    return m


def companion_observer(l):
    n = len(l)
    m = np.zeros((n, n))
    m[:, 0] = -np.asarray(l)
    for i in range(n - 1):
        m[i, i + 1] = 1.0
    return m


def balanced(a, balance):
    if not balance:
        return a
    b, _ = scipy.linalg.matrix_balance(a, permute=False)
    return b


def lmi(mats_shifts, n):
    """max t s.t. I <= P <= kappa I, -(A^T P + P A + s P) - t I >= 0 for each (A, s)."""
    p = cp.Variable((n, n), symmetric=True)
    t = cp.Variable()
    eye = np.eye(n)
    cons = [p >> eye, KAPPA * eye - p >> 0, t >= T_MIN]
    for a, s in mats_shifts:
        cons.append(-(a.T @ p + p @ a + s * p) - t * eye >> 0)
    prob = cp.Problem(cp.Maximize(t), cons)
    try:
        prob.solve(solver=cp.CLARABEL)
    except cp.error.SolverError:
        return "solver error", None
    return prob.status, p.value


def controller(a, rho, balance):
    c = balanced(companion_controller(a), balance)
    return lmi([(c, 0.0), (c, 2.0 * rho)], len(a))


def observer(l, beta, balance):
    ao = balanced(companion_observer(l), balance)
    return lmi([(ao, 2.0 * beta)], len(l))


def beta_star(l, beta_o, balance, steps=6):
    hi = -max(np.real(np.linalg.eigvals(companion_observer(l))))
    lo = beta_o
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        status, _ = observer(l, mid, balance)
        if status == "optimal":
            lo = mid
        else:
            hi = mid
    return lo


def median_time(f, reps):
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def main():
    for p in (2, 8):
        obs = [-3.0 - 4.0 * i / p for i in range(p + 1)]
        # observer gains by python-control: L = coefficients of prod (s - pole), via acker on the
        # observability companion (A_o = A - L c^T with A the shift matrix, c = e_1)
        n = p + 1
        shift = np.eye(n, k=1)
        c = np.zeros((1, n))
        c[0, 0] = 1.0
        l = np.asarray(control.acker(shift.T, c.T, obs)).ravel()
        surf = np.poly(obs[: p - 1])[1:][::-1]  # a_1 .. a_{p-1}
        reps = 30 if p == 2 else 5
        for balance in (False, True):
            tag = "balanced" if balance else "original"
            sc, _ = controller(surf, 0.3, balance)
            so, _ = observer(l, 1.0, balance)
            tc = median_time(lambda: controller(surf, 0.3, balance), reps)
            to = median_time(lambda: observer(l, 1.0, balance), reps)
            tb = median_time(lambda: beta_star(l, 1.0, balance), max(3, reps // 10))
            bs = beta_star(l, 1.0, balance)
            print(
                f"p = {p} ({tag}): controller {tc * 1e3:.2f} ms [{sc}], observer {to * 1e3:.2f} ms "
                f"[{so}], controller + observer {(tc + to) * 1e3:.2f} ms; beta* bisection (6 SDPs) "
                f"{tb * 1e3:.2f} ms (beta* = {bs:.4f}); medians of {reps}"
            )


if __name__ == "__main__":
    main()
