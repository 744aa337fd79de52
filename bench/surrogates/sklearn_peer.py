"""scikit-learn peer for bench/surrogates: the trio GaussianProcessRegressor (with restarts), SVR and a
quadratic least-squares fit, each with brute-force leave-one-out, on a CSV of unit-cube inputs x0..x{d-1}
and output y. Prints one JSON object: seconds for the trio, standardized leave-one-out RMS errors ("press":
every fold refits the hyperparameters too), and GPR's leave-one-out at the kernel fitted on all points
("gpr_fixed_kernel_press", the like of fsidoe's closed form at the fitted theta) with that kernel's theta.
GPR alone is timed both ways too, so that fsidoe's KRG can be timed against it like with like:
"gpr_refit_seconds" (the fit on all points and n refits with the hyperparameters, as in "press") and
"gpr_fixed_seconds" (the n fits with the kernel held, as in "gpr_fixed_kernel_press"), each the best of the
repeats."""
import json
import sys
import time
import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel
from sklearn.linear_model import LinearRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import PolynomialFeatures
from sklearn.svm import SVR


def gpr(d):
    # Length scales over the box fsidoe's KRG searches: theta = 1 / (2 l^2) in [1e-2, 1e3].
    kernel = ConstantKernel(1.0, (1e-3, 1e3)) * RBF(np.full(d, 0.5), (0.022, 7.1))
    return GaussianProcessRegressor(kernel=kernel, normalize_y=True, n_restarts_optimizer=4, random_state=0)


def svr(d):
    return SVR(kernel="rbf", C=1e3, epsilon=0.01, gamma=1.0 / (2 * (0.4 * np.sqrt(d)) ** 2))


def quadratic(d):
    return make_pipeline(PolynomialFeatures(2), LinearRegression())


def loo_rms(make, X, z):
    n, d = X.shape
    make(d).fit(X, z)  # the fit itself, then n refits
    e = np.empty(n)
    for i in range(n):
        keep = np.arange(n) != i
        e[i] = z[i] - make(d).fit(X[keep], z[keep]).predict(X[i : i + 1])[0]
    return float(np.sqrt(np.mean(e**2)))


def best_seconds(repeats, f):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def main():
    data = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    X, y = data[:, :-1], data[:, -1]
    z = (y - y.mean()) / y.std()  # standardized as in fsidoe: RMS PRESS / std(y)
    warnings.simplefilter("ignore", ConvergenceWarning)
    press = {}
    trio = lambda: press.update(
        {name: loo_rms(make, X, z) for name, make in (("GPR", gpr), ("SVR", svr), ("PRS", quadratic))})
    seconds = best_seconds(repeats, trio)
    gpr_refit_seconds = best_seconds(repeats, lambda: loo_rms(gpr, X, z))
    # Leave-one-out with the kernel of the fit on all points held fixed (that fit is not timed).
    full = gpr(X.shape[1]).fit(X, z)
    fixed = lambda d: GaussianProcessRegressor(kernel=full.kernel_, optimizer=None, normalize_y=True)
    fixed_press = []
    gpr_fixed_seconds = best_seconds(repeats, lambda: fixed_press.append(loo_rms(fixed, X, z)))
    theta = 1.0 / (2.0 * np.atleast_1d(full.kernel_.k2.length_scale) ** 2)
    print(json.dumps({"seconds": seconds, "press": press, "gpr_fixed_kernel_press": fixed_press[-1],
                      "gpr_theta": theta.tolist(), "gpr_refit_seconds": gpr_refit_seconds,
                      "gpr_fixed_seconds": gpr_fixed_seconds}))


if __name__ == "__main__":
    main()
