"""What an open-source LAMMPS package carries: its citation and its licence.

* Every pfsph style registers the papers of the model -- Kordilla, Tartakovsky & Geyer (2013) and
  Tartakovsky & Meakin (2005), lammps-package/pfsph_citation.h -- with LAMMPS's citation reminder:
  the DOIs on screen, the BibTeX entries in the file of ``-cite FILE``, listed once however many
  pfsph styles a deck uses.  (These runs are ``run_lammps(..., nocite=False)``: ``-nocite``, which a
  later ``-cite`` does not undo, is left out.)  The decks: tests/decks/drop.lmp with the fixes of a
  production deck (cite_fixes.lmp), tests/decks/cite_style.lmp with one style.
* CITATION.cff is YAML, names the package's version and the three papers by DOI (the model's two
  and LAMMPS's).
* LICENSE is the GNU GPL version 2, the licence pyproject.toml and the C++ headers declare.
"""

from __future__ import annotations

import re
import tomllib

import pytest

from conftest import REPO, deck, model, run_lammps

DOI_KORDILLA = "10.1016/j.advwatres.2013.04.009"
DOI_TARTAKOVSKY = "10.1103/PhysRevE.72.026301"
DOI_LAMMPS = "10.1016/j.cpc.2021.108171"
HEADER = f"pfsph package: doi:{DOI_KORDILLA}, doi:{DOI_TARTAKOVSKY}"

# style -> the name tests/decks/cite_style.lmp knows it by
STYLES = {
    "pair pfsph": "pair_pfsph",
    "pair pfsph/omp": "pair_pfsph_omp",
    "fix pfsph/density": "fix_density",
    "fix pfsph/density/omp": "fix_density_omp",
    "fix pfsph/dt": "fix_dt",
    "fix pfsph/check": "fix_check",
    "fix pfsph/wall/active": "fix_wall_active",
}


def run_cited(workdir, *cite_args, style=None):
    """A drop of the paper's fluid with the pair style and the three fixes of a production deck, 3 steps,
    or (``style``) one pfsph style in an empty box; the citation reminder on (``cite_args``: ``-cite FILE``)."""
    if style is None:
        text, variables = deck("drop.lmp"), {"setup": deck("cite_fixes.lmp"), "steps": 3}
    else:
        text, variables = deck("cite_style.lmp"), {"style": STYLES[style]}
    return run_lammps(text, workdir, vars={**model("paper"), **variables}, extra_args=cite_args, nocite=False)


def test_a_drop_deck_writes_both_papers_once_to_the_cite_file(tmp_path):
    proc = run_cited(tmp_path, "-cite", "cite.txt")
    cite = (tmp_path / "cite.txt").read_text()
    # the terse reminder on screen: the header line with both DOIs, once for four pfsph styles
    assert "CITE-CITE-CITE-CITE" in proc.stdout
    assert proc.stdout.count(f"- {HEADER}\n") == 1, proc.stdout
    # the full text in the file: the header and one BibTeX entry per paper, each once
    assert cite.count(HEADER) == 1
    for key, doi in (("Kordilla2013", DOI_KORDILLA), ("TartakovskyMeakin2005", DOI_TARTAKOVSKY)):
        assert cite.count(f"@Article{{{key},") == 1, cite
        assert f"doi = {{{doi}}}" in cite
    assert "Advances in Water Resources" in cite and "volume = 59" in cite
    assert "pages = {1--14}" in cite
    assert "Phys.\\ Rev.~E" in cite and "volume = 72" in cite and "pages = {026301}" in cite


@pytest.mark.parametrize("style", list(STYLES))
def test_every_style_registers_the_papers(tmp_path, style):
    run_cited(tmp_path, "-cite", "cite.txt", style=style)
    cite = (tmp_path / "cite.txt").read_text()
    assert HEADER in cite and DOI_KORDILLA in cite and DOI_TARTAKOVSKY in cite, f"{style}:\n{cite}"


def test_default_reminder_puts_the_bibtex_in_the_log_and_nocite_silences_it(tmp_path):
    proc = run_cited(tmp_path, style="pair pfsph")
    assert f"- {HEADER}" in proc.stdout and "@Article" not in proc.stdout
    log = proc.log
    assert "@Article{Kordilla2013," in log and "@Article{TartakovskyMeakin2005," in log
    proc = run_cited(tmp_path, "-nocite", style="pair pfsph")
    assert "CITE-CITE" not in proc.stdout and DOI_KORDILLA not in proc.stdout


def test_citation_cff_names_the_package_and_the_three_papers():
    yaml = pytest.importorskip("yaml")
    cff = yaml.safe_load((REPO / "CITATION.cff").read_text())
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    assert cff["cff-version"] == "1.2.0"
    assert cff["type"] == "software" and cff["title"].startswith("pfsph")
    assert cff["version"] == project["version"]
    assert cff["license"] == project["license"]["text"] == "GPL-2.0-only"
    assert cff["authors"] and cff["message"]
    assert cff["preferred-citation"]["doi"] == DOI_KORDILLA
    refs = {ref["doi"]: ref for ref in cff["references"]}
    assert set(refs) == {DOI_KORDILLA, DOI_TARTAKOVSKY, DOI_LAMMPS}
    assert refs[DOI_KORDILLA]["year"] == 2013 and refs[DOI_KORDILLA]["volume"] == 59
    assert refs[DOI_TARTAKOVSKY]["year"] == 2005 and refs[DOI_TARTAKOVSKY]["volume"] == 72
    assert refs[DOI_LAMMPS]["year"] == 2022 and refs[DOI_LAMMPS]["volume"] == 271
    for ref in [cff["preferred-citation"], *refs.values()]:
        assert ref["type"] == "article" and ref["title"] and ref["journal"] and ref["authors"]


def test_license_is_the_gpl_version_2_the_sources_declare():
    text = (REPO / "LICENSE").read_text()
    assert re.match(r"\s*GNU GENERAL PUBLIC LICENSE\s+Version 2, June 1991\s", text)
    assert "END OF TERMS AND CONDITIONS" in text
    sources = sorted((REPO / "lammps-package").glob("*.[ch]*"))
    assert sources
    for path in sources:
        assert "SPDX-License-Identifier: GPL-2.0-only" in path.read_text(), path.name
