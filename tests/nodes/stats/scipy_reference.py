"""Reference values from SciPy for stats_tests. Usage: scipy_reference.py TASK CSV [ARGS].

Prints one "key value" line per result with 17 significant digits. Estimates come from
scipy.stats where it has them; Bland-Altman, the Welch/Student CIs and the Spearman interval
(which SciPy does not provide) are written out here with NumPy and scipy.stats.t/norm so the
C++ code is checked against a second, independent implementation of the same formulas.
"""
import csv
import sys

import numpy as np
from scipy import stats


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) if r[k] != "NA" else np.nan for r in rows]) for k in rows[0]}


def out(**values):
    for k, v in values.items():
        print(k, repr(float(v)))


def describe(d, col):
    x = d[col]
    out(n=len(x), mean=np.mean(x), sd=np.std(x, ddof=1), variance=np.var(x, ddof=1),
        se=stats.sem(x), min=np.min(x), max=np.max(x), median=np.median(x),
        q1=np.percentile(x, 25), q3=np.percentile(x, 75),
        skewness=stats.skew(x, bias=False), kurtosis=stats.kurtosis(x, bias=False))


def ks(d, col):
    x = d[col]
    mu, sd = np.mean(x), np.std(x, ddof=1)
    r = stats.kstest(x, "norm", args=(mu, sd))
    out(d=r.statistic, p=r.pvalue)


def ks_known(d, col, mu, sigma):
    r = stats.kstest(d[col], "norm", args=(float(mu), float(sigma)))
    out(d=r.statistic, p=r.pvalue)


def pearson(d, a, b):
    r = stats.pearsonr(d[a], d[b])
    ci = r.confidence_interval(0.95)
    out(r=r.statistic, p=r.pvalue, ci_lower=ci.low, ci_upper=ci.high)


def spearman(d, a, b):
    r = stats.spearmanr(d[a], d[b])
    n = len(d[a])
    half = stats.norm.ppf(0.975) * np.sqrt(1.06 / (n - 3))
    z = np.arctanh(r.correlation)
    out(rho=r.correlation, p=r.pvalue, ci_lower=np.tanh(z - half), ci_upper=np.tanh(z + half))


def ttest_rel(d, a, b):
    r = stats.ttest_rel(d[a], d[b])
    ci = r.confidence_interval(0.95)
    out(t=r.statistic, p=r.pvalue, df=r.df, ci_lower=ci.low, ci_upper=ci.high)


def ttest_ind(d, a, b):
    x, y = d[a][~np.isnan(d[a])], d[b][~np.isnan(d[b])]
    nx, ny = len(x), len(y)
    diff = np.mean(x) - np.mean(y)
    for name, equal in (("student", True), ("welch", False)):
        r = stats.ttest_ind(x, y, equal_var=equal)
        vx, vy = np.var(x, ddof=1), np.var(y, ddof=1)
        if equal:
            df = nx + ny - 2
            se = np.sqrt(((nx - 1) * vx + (ny - 1) * vy) / df * (1 / nx + 1 / ny))
        else:
            se = np.sqrt(vx / nx + vy / ny)
            df = (vx / nx + vy / ny) ** 2 / ((vx / nx) ** 2 / (nx - 1) + (vy / ny) ** 2 / (ny - 1))
        half = stats.t.ppf(0.975, df) * se
        out(**{f"{name}_t": r.statistic, f"{name}_p": r.pvalue, f"{name}_df": df,
               f"{name}_ci_lower": diff - half, f"{name}_ci_upper": diff + half})


def linregress(d, x, y):
    r = stats.linregress(d[x], d[y])
    out(slope=r.slope, intercept=r.intercept, r=r.rvalue, p=r.pvalue, slope_se=r.stderr,
        intercept_se=r.intercept_stderr)


def bland_altman(d, a, b):
    diff = d[a] - d[b]
    n = len(diff)
    bias, s = np.mean(diff), np.std(diff, ddof=1)
    z = stats.norm.ppf(0.975)
    t = stats.t.ppf(0.975, n - 1)
    se_loa = s * np.sqrt(1 / n + z * z / (2 * (n - 1)))
    lo, hi = bias - z * s, bias + z * s
    slope = stats.linregress((d[a] + d[b]) / 2, diff)
    out(bias=bias, sd=s, bias_ci_lower=bias - t * s / np.sqrt(n), bias_ci_upper=bias + t * s / np.sqrt(n),
        lower=lo, lower_ci_lower=lo - t * se_loa, lower_ci_upper=lo + t * se_loa,
        upper=hi, upper_ci_lower=hi - t * se_loa, upper_ci_upper=hi + t * se_loa,
        slope=slope.slope, slope_p=slope.pvalue)


def corrmatrix(d, *cols):
    for i, a in enumerate(cols):
        for j, b in enumerate(cols):
            if i < j:
                keep = ~np.isnan(d[a]) & ~np.isnan(d[b])
                r = stats.pearsonr(d[a][keep], d[b][keep])
                out(**{f"r_{i}_{j}": r.statistic, f"p_{i}_{j}": r.pvalue, f"n_{i}_{j}": keep.sum()})


def distributions(d):
    # The CSV is a grid of (x, df1, df2, prob, n) points; one result per row.
    for i, (x, df1, df2, p, n) in enumerate(zip(d["x"], d["df1"], d["df2"], d["prob"], d["n"])):
        out(**{f"norm_cdf_{i}": stats.norm.cdf(x), f"norm_sf_{i}": stats.norm.sf(x),
               f"norm_ppf_{i}": stats.norm.ppf(p),
               f"t_cdf_{i}": stats.t.cdf(x, df1), f"t_sf_{i}": stats.t.sf(x, df1),
               f"t_ppf_{i}": stats.t.ppf(p, df1),
               f"f_sf_{i}": stats.f.sf(abs(x), df1, df2), f"f_ppf_{i}": stats.f.ppf(p, df1, df2),
               f"chi2_sf_{i}": stats.chi2.sf(abs(x), df1),
               f"kolmogorov_sf_{i}": stats.kstwobign.sf(abs(x) / 2),
               f"kstwo_sf_{i}": stats.kstwo.sf(abs(x) / 10, int(n))})


if __name__ == "__main__":
    task, path, *args = sys.argv[1:]
    data = load(path)
    globals()[task](data, *args)
