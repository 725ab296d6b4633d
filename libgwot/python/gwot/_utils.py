"""POT's helpers: gwot.unif (uniform histogram) and gwot.dist (pairwise distances)."""
import numpy as np

from . import _common as c

# The metrics of gwot::pairwise_distances (gwot/distance.hpp), spelled as SciPy's cdist.
METRICS = ("sqeuclidean", "euclidean", "cityblock", "chebyshev", "minkowski", "cosine",
           "correlation", "canberra", "braycurtis", "hamming")


def unif(n, type_as=None):
    """Uniform histogram of n bins (each 1/n), as ot.unif; dtype of type_as when given (float32
    or float64), else float64."""
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (int, np.integer)):
        raise ValueError(f"argument 'n' must be an integer, got {type(n).__name__}")
    if n < 1:
        raise ValueError(f"argument 'n' must be >= 1, got {n}")
    dt = np.float64
    if type_as is not None and np.asarray(type_as).dtype == np.float32:
        dt = np.float32
    return np.full(int(n), 1.0 / int(n), dtype=dt)


def dist(x1, x2=None, metric="sqeuclidean", p=2, w=None):
    """Pairwise distances between the rows of x1 (n, d) and x2 (m, d) (x2 = x1 when None), as
    ot.dist: metric one of METRICS (SciPy's names), p Minkowski's exponent, w Minkowski's
    coordinate weights. Returns an (n, m) array, float32 when the points are float32.

    Differences from POT: metrics outside METRICS (and callables) are a ValueError, not a
    call to scipy.spatial.distance.cdist; w is accepted for 'minkowski' only; a row on which
    the metric is undefined (a zero row for 'cosine', ...) is a ValueError naming it, where
    SciPy returns NaN."""
    if not isinstance(metric, str):
        raise ValueError("argument 'metric' must be a metric name (one of " + ", ".join(METRICS) +
                         "); callables are not supported")
    if metric not in METRICS:
        raise ValueError(f"argument 'metric': unknown metric '{metric}' (known: {', '.join(METRICS)})")
    X1 = c.as_numeric(x1, "x1", ndim=2)
    X2 = X1 if x2 is None else c.as_numeric(x2, "x2", ndim=2)
    dt = c.solver_dtype(X1, X2)
    ww = np.empty(0) if w is None else np.ascontiguousarray(c.as_numeric(w, "w", ndim=1), dtype=np.float64)
    return c.lowlevel("dist", dt)(c.dense(X1, dt), c.dense(X2, dt), metric, float(p), ww)
