"""The plugin refuses a LAMMPS of another version, with a clear message.

A plugin built for one LAMMPS version has that version's class layouts
compiled in; in another version it would fail to load (missing symbols) or,
worse, load and compute with wrong offsets.  ``pfsphplugin.so`` is a loader
that checks ``lammps_version()`` before it opens the styles.

These tests need two LAMMPS builds of different versions, given by
environment variables (``make test-openmpi`` sets them; otherwise skipped):

* ``PFSPH_FOREIGN_LMP``: an ``lmp`` of another version than the plugin under
  test (``PFSPH_PLUGIN``, else the installed wheel plugin) was built for;
* ``PFSPH_FOREIGN_PLUGIN``: a ``pfsphplugin.so`` built for another version
  than the LAMMPS under test (``PFSPH_LMP``).
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

import conftest
from conftest import deck, run_lammps

MESSAGE = re.compile(
    r"ERROR: pfsph plugin was built for LAMMPS version '([^']+)' but is loaded into LAMMPS "
    r"version '([^']+)'; rebuild pfsph against this LAMMPS\. No pfsph styles were registered\."
)

# the plugin list before and after the load, then a pfsph command
DECK = deck("version_check.lmp")


def _plugin_under_test() -> Path:
    if conftest.PLUGIN:
        return Path(conftest.PLUGIN)
    from pfsph.plugin import plugin_path

    return plugin_path()


def _pfsph_entries(text: str) -> int:
    return len(re.findall(r"style plugin pfsph", text))


def _check_refused(run, host_lmp):
    out = run.output
    m = MESSAGE.search(out)
    assert m, f"no version-mismatch message in the output of {host_lmp}:\n{out[-2000:]}"
    assert m.group(1) != m.group(2)
    before, _, rest = out.partition("--- load ---")
    after = rest.partition("--- after ---")[0]
    # the refused plugin added no styles (a wheel lmp may have auto-loaded its own pfsph)
    assert _pfsph_entries(after) == _pfsph_entries(before)
    return m


@pytest.mark.skipif(not os.environ.get("PFSPH_FOREIGN_LMP"), reason="PFSPH_FOREIGN_LMP not set")
def test_plugin_refuses_foreign_lammps(tmp_path, monkeypatch):
    """The plugin under test, loaded into a LAMMPS of another version."""
    plugin = _plugin_under_test()
    foreign = os.environ["PFSPH_FOREIGN_LMP"]
    monkeypatch.setattr(conftest, "LMP", Path(foreign))
    monkeypatch.setattr(conftest, "PLUGIN", "")
    run = run_lammps(DECK, tmp_path, vars={"plugin": plugin}, check=False)
    _check_refused(run, foreign)


@pytest.mark.skipif(not os.environ.get("PFSPH_FOREIGN_PLUGIN"), reason="PFSPH_FOREIGN_PLUGIN not set")
def test_foreign_plugin_is_refused(tmp_path, monkeypatch):
    """A plugin built for another version, loaded into the LAMMPS under test."""
    monkeypatch.setattr(conftest, "PLUGIN", "")
    run = run_lammps(DECK, tmp_path, vars={"plugin": os.environ["PFSPH_FOREIGN_PLUGIN"]}, check=False)
    _check_refused(run, conftest.LMP)
    if not _pfsph_entries(run.output):
        # nothing else provides pfsph in this lmp: the pair style must be unknown
        assert run.returncode != 0
        assert re.search(r"Unrecognized pair style 'pfsph'|Unrecognized pair style pfsph", run.output)
