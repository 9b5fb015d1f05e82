"""The paper's method on the simulated paper scenario (issue 5, point 3).

Scenario: 90 positions, amplitude 3.23 V, bias 0.1 V, 2.1 mV noise on each position's
window mean, heading 194.9167 deg, ADC 24 bit / 10 V. The records are synthesised on the
host with the plant's model (quantised to the ADC's window sums as the core reports them):
one RTL seek through the simulated instrument takes tens of seconds (bench/monte_carlo.py),
so 200 seeks times five networks would take hours; the fitting code is the same one
`nsfpga fit --method all` runs on a records file.

1. Table 1: for N = 3, 5, 8, 10, 20 hidden neurons, the BP fit's residual sum and residual
   std (mean over the seeks of the first block), beside the LS fit's.
2. LS versus BP heading spread (std of the heading about the truth, arcsec) over 6 and over
   200 seeks, the Cramer-Rao bound sqrt(2/n) sigma / A (eq. 12) beside them.

    .venv/bin/python bench/bp_table1.py [--seeks 200] [--quick]
"""

from __future__ import annotations

import argparse
import math
import time
import warnings

import numpy as np

from nsfpga.bp_fit import fit_bp
from nsfpga.estimators import crb_arcsec, fit_ls, wrap_deg_diff
from nsfpga.training import FewPointsWarning

N_POS, AMP, BIAS, NOISE, PSI = 90, 3.23, 0.1, 2.1e-3, 194.9167
LSB = 10.0 / 2**23
TABLE1_N = (3, 5, 8, 10, 20)


def seek(seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    th = 2 * np.pi * np.arange(N_POS) / N_POS
    v = BIAS + AMP * np.cos(th - math.radians(PSI)) + rng.normal(0, NOISE, N_POS)
    return th, np.round(v / LSB * 1000) / 1000 * LSB  # window sums of 1000 samples


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeks", type=int, default=200, help="seeks of the long block")
    ap.add_argument("--hidden", type=int, default=5, help="N of the heading comparison")
    ap.add_argument("--quick", action="store_true", help="20 seeks, table on 3 seeks")
    args = ap.parse_args()
    seeks = 20 if args.quick else args.seeks
    t0 = time.perf_counter()
    warnings.simplefilter("ignore", FewPointsWarning)
    table_seeks = 3 if args.quick else 6
    print(f"Paper scenario: {N_POS} positions, A = {AMP} V, sigma = {NOISE * 1e3} mV per "
          f"position, host-synthesised records; LM, 2000 epochs")
    print(f"\nTable 1 (mean over {table_seeks} seeks): residual sum and std [mV]")
    print(f"{'fit':>8s} {'sum':>12s} {'std':>8s} {'rms heading err':>16s}")
    rows = {}
    for n in ("ls", *TABLE1_N):
        s_sum, s_std, s_err = [], [], []
        for k in range(table_seeks):
            th, y = seek(1000 + k)
            if n == "ls":
                f = fit_ls(th, y)
                r, h = f.residuals, f.heading_deg
            else:
                b = fit_bp(th, y, hidden=n, seed=k)
                r, h = b.residuals, b.heading_deg
            s_sum.append(float(np.sum(r)))
            s_std.append(float(np.std(r, ddof=1)))
            s_err.append(wrap_deg_diff(h, PSI) * 3600)
        rows[n] = (np.mean(s_sum), np.mean(s_std))
        name = "LS" if n == "ls" else f"1:{n}:1"
        print(f"{name:>8s} {np.mean(s_sum) * 1e3:12.3e} {np.mean(s_std) * 1e3:8.4f} "
              f"{math.sqrt(np.mean(np.square(s_err))):15.2f}\"")
    ls_err, bp_err = [], []
    for k in range(seeks):
        th, y = seek(2000 + k)
        ls_err.append(wrap_deg_diff(fit_ls(th, y).heading_deg, PSI) * 3600)
        bp_err.append(wrap_deg_diff(fit_bp(th, y, hidden=args.hidden, seed=k).heading_deg,
                                    PSI) * 3600)
    crb = crb_arcsec(N_POS, NOISE, AMP)
    print(f"\nHeading spread about the truth (std, mean) [arcsec], BP 1:{args.hidden}:1; "
          f"Cramer-Rao bound {crb:.2f}\"")
    print(f"{'seeks':>6s} {'LS std':>8s} {'LS mean':>8s} {'BP std':>8s} {'BP mean':>8s} "
          f"{'BP-LS rms':>9s} {'CRB':>6s}")
    for m in sorted({6, seeks}):
        a, b = np.array(ls_err[:m]), np.array(bp_err[:m])
        print(f"{m:6d} {a.std(ddof=1):8.2f} {a.mean():8.2f} {b.std(ddof=1):8.2f} "
              f"{b.mean():8.2f} {math.sqrt(np.mean((b - a) ** 2)):9.2f} {crb:6.2f}")
    print(f"\n({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main()
