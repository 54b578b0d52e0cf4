"""Make the figures the documentation shows (docs/images/): run every example script at its default
settings, and ``ancf-models run`` for the README's picture, then keep each PNG as a 256-colour copy.

    python docs/make_figures.py

About three minutes on 2 cores.  The figures are committed (the documentation build does not run the
examples, which would take minutes); run this again when an engine or a figure changes.
"""
import os
import pathlib
import subprocess
import sys
import tempfile

from PIL import Image

DOCS = pathlib.Path(__file__).resolve().parent
IMAGES = DOCS / "images"
EXAMPLES = DOCS.parent / "examples"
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


def keep(source: pathlib.Path, name: str) -> None:
    """Save ``source`` as docs/images/``name``, quantized to 256 colours (a third of the size, the same look)."""
    with Image.open(source) as picture:
        picture.convert("RGB").quantize(256).save(IMAGES / name, optimize=True)
    print(f"wrote {os.path.relpath(IMAGES / name)}")


def main() -> None:
    IMAGES.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for script, names in FIGURES.items():
            out = pathlib.Path(tmp) / script
            subprocess.run([sys.executable, str(EXAMPLES / script), str(out)], check=True, timeout=1800)
            for name in names:
                keep(out / name, name)
        name, argv = README_PICTURE
        picture = pathlib.Path(tmp) / name
        subprocess.run([sys.executable, "-m", "ancf_models", *argv, "--shapes", str(picture)], check=True,
                       timeout=600)
        keep(picture, name)


if __name__ == "__main__":
    main()
