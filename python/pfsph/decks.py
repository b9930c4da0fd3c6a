"""Where the decks are: the files of ``inputs/``, in the working directory or installed with the package.

The decks (``inputs/<experiment>.lmp``), the model's include files (``inputs/params_<set>.lmp``,
written from :mod:`pfsph.params`) and the blocks the decks share (``inputs/pfsph_model.lmp``: pair style,
coefficients, density fix and wall; ``inputs/start_or_resume.lmp``: a start from the data file or a
restart) are installed with the package, so that ``pfsph`` runs them from any folder; a working tree's
``inputs/`` wins over the installed copy.  The decks find the shared blocks in ``${inputs}``
(default ``inputs``, relative to the working folder); :func:`pfsph.run.run_deck` passes the folder.
"""

from __future__ import annotations

from pathlib import Path

from .errors import MissingFileError
from .params import model_set


def find_deck(name: str) -> Path:
    """A file of ``inputs/`` (deck or include file): the working directory's, else the installed copy."""
    here = Path(__file__).resolve().parent
    # the working directory, the installed package (pfsph/inputs), the checkout of an editable install
    for base in (Path.cwd(), here, here.parents[1]):
        path = base / "inputs" / name
        if path.is_file():
            return path
    raise MissingFileError(f"inputs/{name} not found in {Path.cwd()} nor in the installed package: "
                           "reinstall pfsph (pip install .)")


def include_path(name: str = "calibrated") -> Path:
    """The deck include file of the set ``name``: the working tree's ``inputs/``, else the installed copy."""
    model_set(name)
    return find_deck(f"params_{name}.lmp")
