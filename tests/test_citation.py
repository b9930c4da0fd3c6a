"""What an open-source LAMMPS package carries: its citation and its licence.

* Every pfsph style registers the papers of the model -- Kordilla, Tartakovsky & Geyer (2013) and
  Tartakovsky & Meakin (2005), lammps-package/pfsph_citation.h -- with LAMMPS's citation reminder:
  the DOIs on screen, the BibTeX entries in the file of ``-cite FILE``, listed once however many
  pfsph styles a deck uses.  (``run_lammps`` passes ``-nocite``, which a later ``-cite`` does not
  undo, so these runs call ``lmp`` themselves.)
* CITATION.cff is YAML, names the package's version and the three papers by DOI (the model's two
  and LAMMPS's).
* LICENSE is the GNU GPL version 2, the licence pyproject.toml and the C++ headers declare.
"""

from __future__ import annotations

import os
import re
import subprocess
import tomllib

import pytest

from conftest import LMP, PLUGIN, REPO

DOI_KORDILLA = "10.1016/j.advwatres.2013.04.009"
DOI_TARTAKOVSKY = "10.1103/PhysRevE.72.026301"
DOI_LAMMPS = "10.1016/j.cpc.2021.108171"
HEADER = f"pfsph package: doi:{DOI_KORDILLA}, doi:{DOI_TARTAKOVSKY}"

# a drop of the paper's fluid: pair style and the three fixes of a production deck, 3 steps
DROP = """
units lj
atom_style atomic
atom_modify map yes
boundary p p p
comm_modify vel yes
lattice fcc 39.2
region box block 0 6 0 6 0 6 units box
create_box 1 box
region drop sphere 3 3 3 1.6 units box
create_atoms 1 region drop
mass * 1.0
velocity all create 0.01 4928 loop geom
pair_style pfsph 1.0 cohesion shared
pair_coeff * * 0.05 0.1
fix dens all pfsph/density eos vdw 1.6 3.0 0.3333333333 scale 16.9975
fix dt all pfsph/dt
fix chk all pfsph/check
fix nve all nve
run 3
"""

# an empty box with a fluid and a wall type: enough to create any pfsph style (no run)
BOX = """
units lj
atom_style atomic
region box block 0 2 0 2 0 2 units box
create_box 2 box
group fluid type 1
group wall type 2
"""

EOS = "eos vdw 1.6 3.0 0.3333333333 scale 16.9975"
STYLES = {
    "pair pfsph": "pair_style pfsph 1.0",
    "pair pfsph/omp": "pair_style pfsph/omp 1.0",
    "fix pfsph/density": f"fix dens all pfsph/density {EOS}",
    "fix pfsph/density/omp": f"fix dens all pfsph/density/omp {EOS}",
    "fix pfsph/dt": "fix dt all pfsph/dt",
    "fix pfsph/check": "fix chk all pfsph/check",
    "fix pfsph/wall/active": "fix act wall pfsph/wall/active fluid",
}


def run_cited(deck: str, workdir, *cite_args: str) -> subprocess.CompletedProcess:
    """Run ``deck`` in ``workdir`` with the citation reminder on (``cite_args``: ``-cite FILE``)."""
    (workdir / "in.lmp").write_text(f"plugin load {PLUGIN}\n{deck}" if PLUGIN else deck)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    args = [str(LMP), "-in", "in.lmp", "-log", "log.lammps", *cite_args]
    proc = subprocess.run(args, cwd=workdir, capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


def test_a_drop_deck_writes_both_papers_once_to_the_cite_file(tmp_path):
    proc = run_cited(DROP, tmp_path, "-cite", "cite.txt")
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
    run_cited(BOX + STYLES[style] + "\n", tmp_path, "-cite", "cite.txt")
    cite = (tmp_path / "cite.txt").read_text()
    assert HEADER in cite and DOI_KORDILLA in cite and DOI_TARTAKOVSKY in cite, f"{style}:\n{cite}"


def test_default_reminder_puts_the_bibtex_in_the_log_and_nocite_silences_it(tmp_path):
    proc = run_cited(BOX + STYLES["pair pfsph"] + "\n", tmp_path)
    assert f"- {HEADER}" in proc.stdout and "@Article" not in proc.stdout
    log = (tmp_path / "log.lammps").read_text()
    assert "@Article{Kordilla2013," in log and "@Article{TartakovskyMeakin2005," in log
    proc = run_cited(BOX + STYLES["pair pfsph"] + "\n", tmp_path, "-nocite")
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
