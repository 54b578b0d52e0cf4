"""Is ``estimate_error`` honest?  The whole table of docs/accuracy.md.

    python benchmarks/honesty.py [OUT.csv]

Runs every subject below at each of its settings with ``estimate_error=True``, on both ANCF
engines, and compares each output's estimated largest error with its true error (against
the shipped converged solution, or, for a changed parameter set, against the converged limit
computed here on a small ladder).  Prints the table and the two criteria of
:mod:`ancf_models.studies.estimate_honesty`; writes the table as CSV (default honesty.csv).  Takes
about 25 minutes on 2 cores (docs/honesty.md).
"""
import sys

from ancf_models import Pendulum, SliderCrank, SpinUpBeam
from ancf_models.problems.ladders import Ladder
from ancf_models.runtime.atomic import write_csv
from ancf_models.studies.estimate_honesty import Setting, Subject, changed, measure, verdict

ENGINES = ("exudyn", "reference")
DYNAMIC = tuple(Setting(f, h) for f in (1, 2) for h in (1e-3, 5e-4, 2.5e-4))
SPIN = tuple(Setting(f, h) for f in (1, 2) for h in (1e-2, 5e-3, 2.5e-3))
SMALL = Ladder((1, 2, 4), (1e-4, 5e-5, 2.5e-5))


def subjects():
    """The named cases with their shipped converged solutions, and changed parameter sets."""
    named = [("pendulum", Pendulum(), 1.0, 1e-3, DYNAMIC), ("slider-crank-eq45", SliderCrank(), 1.2, 1e-3, DYNAMIC),
             ("slider-crank-eq46", SliderCrank(moment="eq46"), 2.0, 1e-3, DYNAMIC),
             ("spin-up-beam", SpinUpBeam(), 20.0, 1e-2, SPIN)]
    for engine in ENGINES:
        for name, spec, t_end, sample, settings in named:
            yield Subject(name, spec, t_end, sample, settings, engine, truth=name)
        yield Subject("pendulum E 3e9, L 0.5 m", changed(Pendulum(), youngs_modulus=3e9, length=0.5), 0.5, 1e-3,
                      DYNAMIC, engine, ladder=SMALL)
        yield Subject("slider-crank eq45, rod E 1e8", changed(SliderCrank(), rod__youngs_modulus=1e8), 0.6, 1e-3,
                      DYNAMIC, engine, ladder=SMALL)


def main(path="honesty.csv"):
    pairs = measure(list(subjects()), progress=lambda done, total, case: print(
        f"[{done}/{total}] {case.label}", file=sys.stderr))
    header = ["subject", "engine", "mesh factor", "step", "output", "estimated", "true", "ratio", "truth bar", "peak",
              "resolved"]
    rows = [[p.label, p.engine, p.factor, p.step, p.output, p.estimated, p.true, p.ratio, p.bar, p.peak,
             int(p.resolved)] for p in pairs]
    write_csv(path, header, rows, fmt="%.4g")
    for row in rows:
        print(" ".join(str(c) if not isinstance(c, float) else f"{c:.3g}" for c in row))
    found = verdict(pairs)
    print(f"{found['within']} of {found['resolved']} resolved pairs within a factor 3 ({100 * found['share']:.0f} %); "
          f"{len(found['low'])} pairs above 1 % of peak estimated below a third; "
          f"{found['not_estimated']} pairs not estimated (their refined runs failed); "
          f"{'honest' if found['passed'] else 'NOT HONEST'} ({found['pairs']} pairs in all); table in {path}")
    return 0 if found["passed"] else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
