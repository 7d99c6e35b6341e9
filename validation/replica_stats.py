"""Independent replicas taken together, for the validation scripts: the mean and its standard
error combining the replicas' scatter with each one's own error (DerSimonian-Laird random effects,
as crates/coating/src/replicas.rs does; written here again, independently, in Python).
"""
import math


def combine(values, errors):
    """(mean, combined standard error) of the finite `values` with their own `errors`."""
    pairs = [(y, s * s if s is not None and math.isfinite(s) else 0.0)
             for y, s in zip(values, errors) if y is not None and math.isfinite(y)]
    n = len(pairs)
    if n == 0:
        return float("nan"), float("nan")
    mean = sum(y for y, _ in pairs) / n
    within = sum(v for _, v in pairs)
    if n == 1:
        return mean, math.sqrt(within)
    if any(v <= 0 for _, v in pairs):
        tau2 = sum((y - mean) ** 2 for y, _ in pairs) / (n - 1)
    else:
        w = [1.0 / v for _, v in pairs]
        total = sum(w)
        wmean = sum(wi * y for wi, (y, _) in zip(w, pairs)) / total
        q = sum(wi * (y - wmean) ** 2 for wi, (y, _) in zip(w, pairs))
        tau2 = max(0.0, (q - (n - 1)) / (total - sum(wi * wi for wi in w) / total))
    return mean, math.sqrt(within + n * tau2) / n
