"""Input handling shared by the wrappers: dtype policy, shape checks, dispatch.

Dtype policy (that of POT / scipy): float32 and float64 arrays are used as they are; any
other real numeric dtype (bool, integers, float16, longdouble) is cast to float64. The
solver runs in float32 only when every non-empty floating input is float32, otherwise in
float64. Complex, object and string arrays are rejected with ValueError. Values (NaN, inf,
negative weights, mass mismatch) are checked by the C++ layer, whose gwot::invalid_argument
arrives as gwot.InvalidArgument, a subclass of ValueError with the C++ message.
"""
import warnings

import numpy as np

from . import _gwot

_FLOAT_DTYPES = (np.dtype(np.float32), np.dtype(np.float64))


def as_numeric(x, name, ndim=None):
    """np.asarray(x), checked to be real numeric (or bool) and of dimension ndim."""
    arr = np.asarray(x)
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"argument '{name}' must contain real numbers, got dtype {arr.dtype}")
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"argument '{name}' must be a {ndim}-D array, got shape {arr.shape}")
    return arr


def solver_dtype(*arrays):
    """float32 when every non-empty input is float32, else float64 (None entries ignored)."""
    dts = [np.dtype(a.dtype) for a in arrays if a is not None and np.prod(a.shape) > 0]
    if dts and all(d == np.float32 for d in dts):
        return np.dtype(np.float32)
    return np.dtype(np.float64)


def dense(arr, dtype):
    """C-contiguous array of dtype (a no-op, hence no copy, when it already is one)."""
    return np.ascontiguousarray(arr, dtype=dtype)


def weights(x, name, dtype):
    """Histogram argument: None or empty means uniform (an empty array for the C++ layer)."""
    if x is None:
        return np.empty(0, dtype=dtype)
    arr = as_numeric(x, name)
    if arr.size == 0:
        return np.empty(0, dtype=dtype)
    if arr.ndim != 1:
        raise ValueError(f"argument '{name}' must be a 1-D array, got shape {arr.shape}")
    return dense(arr, dtype)


def weights_raw(x, name):
    """Validated but not yet converted histogram (for the dtype decision); None when absent."""
    if x is None:
        return None
    arr = as_numeric(x, name)
    return arr if arr.size > 0 else None


def empty_matrix(dtype):
    return np.empty((0, 0), dtype=dtype)


def lowlevel(base, dtype):
    """The compiled binding of `base` for dtype (float32 -> base_f32, float64 -> base_f64)."""
    return getattr(_gwot, base + ("_f32" if np.dtype(dtype) == np.float32 else "_f64"))


def check_kwargs(func, kwargs, allowed):
    unknown = sorted(set(kwargs) - set(allowed))
    if unknown:
        raise TypeError(f"{func}() got unexpected keyword argument(s): {', '.join(unknown)}")


def warn(message, stacklevel=3):
    warnings.warn(message, UserWarning, stacklevel=stacklevel)


def is_sparse(x):
    try:
        import scipy.sparse as sp
    except ImportError:  # pragma: no cover - scipy is optional for dense use
        return False
    return sp.issparse(x)


def sparse_csr(x, name, dtype):
    """CSR copy/view of a scipy.sparse matrix with sorted, summed indices, of dtype."""
    import scipy.sparse as sp

    if x.dtype.kind not in "biuf":
        raise ValueError(f"argument '{name}' must contain real numbers, got dtype {x.dtype}")
    if len(x.shape) != 2:
        raise ValueError(f"argument '{name}' must be a 2-D matrix, got shape {x.shape}")
    c = sp.csr_matrix(x, dtype=dtype)
    if not c.has_canonical_format:
        c = c.copy()
        c.sum_duplicates()
    return c
