"""``python -m ancf_models``: the command line (:mod:`ancf_models.cli`), its usage lines naming itself so."""
import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main(prog="python -m ancf_models"))
