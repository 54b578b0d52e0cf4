"""How far is the indicator from the truth and from the estimate?  The table of docs/honesty.md.

    python benchmarks/indicator_calibration.py [OUT.csv]

Runs :func:`ancf_models.studies.indicator_calibration.measure` on every named dynamic case with a
shipped converged solution and every mechanism of its ``rigid_parts`` (with
examples/rigid_crank.toml), on the three engines at three steps each; prints one row per output,
the summary and the table by case and engine that docs/honesty.md quotes; writes the rows as CSV
(default indicator_calibration.csv).  About 5 minutes on 2 cores.
"""
import pathlib
import sys

from ancf_models.runtime.atomic import write_csv
from ancf_models.studies.indicator_calibration import by_case, measure, rigid_parts, summary

#: The rigid crank's mechanism file.
CRANK = pathlib.Path(__file__).resolve().parent.parent / "examples" / "rigid_crank.toml"


def main(path="indicator_calibration.csv"):
    rows = measure(mechanisms=rigid_parts(CRANK), log=lambda line: print(line, flush=True))
    print(f"{'case':40s} {'engine':9s} {'step':>8s} {'output':26s} {'indicator':>9s} {'estimate':>9s} "
          f"{'true':>9s} {'ind/true':>8s} {'est/true':>8s}")
    for r in rows:
        ratios = f"{r['indicator'] / r['true']:8.2g} {r['estimate'] / r['true']:8.2g}"
        print(f"{r['case']:40s} {r['engine']:9s} {r['step']:8.2g} {r['output']:26s} {r['indicator']:9.2e} "
              f"{r['estimate']:9.2e} {r['true']:9.2e} {ratios}")
    print("\n".join(summary(rows)))
    print("\n".join(by_case(rows)))
    names = list(rows[0])
    write_csv(path, names, [[r[n] for n in names] for r in rows])


if __name__ == "__main__":
    main(*sys.argv[1:])
