"""Make the figures the documentation shows (docs/images/): run every example script at its default
settings, and ``ancf-models run`` for the README's picture, draw the validation and benchmark figures of
docs/figures.md's before/after pairs, then keep each PNG as a 256-colour copy.

    python docs/make_figures.py
    python docs/make_figures.py --before CHECKOUT

About three minutes on 2 cores.  The figures are committed (the documentation build does not run the
examples, which would take minutes); run this again when an engine or a figure changes.  With
``--before``, only the "before" pictures of docs/figures.md's pairs (:data:`PAIRS`, :data:`SHOWN`) into
docs/images/before/, each drawn by the code of another checkout of the repository (its package and its
examples), e.g. the package before its figure style: ``git worktree add /tmp/before 9ce5a0f^1``.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile

from PIL import Image

from ancf_models.problems.cases import CASES, NamedCase
from ancf_models.reports import bench
from ancf_models.reports.figures import plot_comparison
from ancf_models.studies import validate

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent
IMAGES = DOCS / "images"
#: Where the "before" pictures of the pairs go.
BEFORE = IMAGES / "before"
#: Example script -> the figures of it the documentation shows (docs/figures.md).
FIGURES = {
    "paper_figures.py": ("fig4_pendulum_angle.png", "fig5_pendulum_tip_deflection.png", "fig7_slider_eq45.png",
                         "fig8_slider_eq46.png", "fig9_rod_midpoint_eq45.png", "fig10_rod_midpoint_eq46.png",
                         "slider_crank_eq45_configurations_reference.png",
                         "slider_crank_eq45_configurations_ffr.png"),
    "convergence_studies.py": ("pendulum_mesh.png", "rod_mesh.png", "cantilever_mesh.png", "eq45_parting.png"),
    "ffr_studies.py": ("ffr_modes.png", "ffr_eq45_parting.png"),
    "spin_up_beam.py": ("spin_up_tip_deflection.png", "spin_up_linear_ffr.png", "spin_up_axial.png",
                        "spin_up_shapes.png"),
}
#: The README's picture: ``ancf-models run`` arguments.
README_PICTURE = ("slider_crank_eq45_shapes.png", ["run", "slider-crank", "--engine", "reference", "--t-end", "1.2"])
#: The case whose ``validate`` figure docs/figures.md shows (every engine), and over what span (s): shorter
#: than the case's, so that the picture's file stays small.
VALIDATION_CASE, VALIDATION_SPAN = "slider-crank-eq46", 0.6
#: The saved report of a quick ``bench`` run the benchmark figures are drawn from (nothing is timed here).
BENCH_REPORT = ROOT / "tests" / "data" / "bench_quick.json"
#: The figures of docs/figures.md's before/after pairs that no example draws (:func:`draw_pairs`).
PAIRS = (f"validation_{VALIDATION_CASE.replace('-', '_')}.png", "work_precision_physical_pendulum.png",
         "scaling.png")
#: The example's figure of the pairs: (example script, figure); the README's picture is the other.
SHOWN = ("spin_up_beam.py", "spin_up_axial.png")


def keep(source: pathlib.Path, name: str, folder: pathlib.Path = IMAGES) -> None:
    """Save ``source`` as ``folder``/``name``, quantized to 256 colours (a third of the size, the same look)."""
    folder.mkdir(exist_ok=True)
    with Image.open(source) as picture:
        picture.convert("RGB").quantize(256).save(folder / name, optimize=True)
    print(f"wrote {os.path.relpath(folder / name)}")


def draw_pairs(out: pathlib.Path) -> None:
    """Draw :data:`PAIRS` into ``out`` with the ``ancf_models`` imported: ``validate``'s figure of
    :data:`VALIDATION_CASE` over :data:`VALIDATION_SPAN` and ``bench``'s figures of :data:`BENCH_REPORT`."""
    case = next(NamedCase(c.name, c.spec, VALIDATION_SPAN) for c in CASES if c.name == VALIDATION_CASE)
    [(_, results)] = validate.measure(cases=[case])
    plot_comparison(list(results.values()), out / PAIRS[0], title=case.name)
    drawn = bench.plot_report(json.loads(BENCH_REPORT.read_text()), out)
    for name in PAIRS[1:]:
        if out / name not in drawn:
            raise SystemExit(f"bench drew no {name}")


def make(tmp: pathlib.Path, folder: pathlib.Path, checkout: pathlib.Path | None) -> None:
    """Run the examples (every one, or with ``checkout`` only :data:`SHOWN`'s), ``ancf-models run`` for the
    README's picture and :func:`draw_pairs`, all with the code of ``checkout`` (default: this checkout),
    keeping their figures in ``folder``."""
    code = checkout or ROOT   # every figure drawn by this code, whatever is installed
    common = dict(check=True, cwd=code, env=dict(os.environ, PYTHONPATH=str(code)))   # cwd: ``-m`` puts it first
    examples = code / "examples"
    figures = {SHOWN[0]: (SHOWN[1],)} if checkout else FIGURES
    for script, names in figures.items():
        out = tmp / script
        subprocess.run([sys.executable, str(examples / script), str(out)], timeout=1800, **common)
        for name in names:
            keep(out / name, name, folder)
    name, argv = README_PICTURE
    subprocess.run([sys.executable, "-m", "ancf_models", *argv, "--shapes", str(tmp / name)], timeout=600, **common)
    keep(tmp / name, name, folder)
    pairs = tmp / "pairs"
    pairs.mkdir()
    subprocess.run([sys.executable, __file__, "--draw-pairs", str(pairs)], timeout=1800, **common)
    for name in PAIRS:
        keep(pairs / name, name, folder)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--before", metavar="CHECKOUT", type=pathlib.Path,
                        help="draw the pairs' before pictures with this checkout's code, into docs/images/before/")
    parser.add_argument("--draw-pairs", metavar="DIR", type=pathlib.Path, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.draw_pairs:
        draw_pairs(args.draw_pairs)
        return
    with tempfile.TemporaryDirectory() as tmp:
        make(pathlib.Path(tmp), BEFORE if args.before else IMAGES, args.before.resolve() if args.before else None)


if __name__ == "__main__":
    main()
