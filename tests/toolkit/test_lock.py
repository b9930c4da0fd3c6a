"""The locked Python environment (requirements/, `make lock`).

What a fresh machine installs is what CI tested only if the lock is complete,
hashed, in step with pyproject.toml, and what the test environment holds.
"""

from __future__ import annotations

import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

REPO = Path(__file__).resolve().parents[2]
REQS = REPO / "requirements"
INSTALLERS = {"pip", "setuptools", "wheel"}


def lock_pythons() -> list[str]:
    """The Pythons named by LOCK_PYTHONS in the Makefile."""
    m = re.search(r"^LOCK_PYTHONS\s*:=\s*(.+)$", (REPO / "Makefile").read_text(), re.M)
    assert m, "Makefile defines no LOCK_PYTHONS"
    return m.group(1).split()


def read_lock(path: Path) -> dict[str, tuple[str, list[str]]]:
    """{canonical name: (version, [sha256 hashes])} of a `uv pip compile --generate-hashes` file."""
    text = re.sub(r"\\\n", " ", path.read_text())
    pins: dict[str, tuple[str, list[str]]] = {}
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.match(r"([A-Za-z0-9._-]+)==(\S+)\s*(.*)$", line)
        assert m, f"{path.name}: not an exact pin: {line!r}"
        hashes = re.findall(r"--hash=sha256:([0-9a-f]{64})", m.group(3))
        assert hashes, f"{path.name}: {m.group(1)} has no sha256 hash"
        rest = re.sub(r"--hash=sha256:[0-9a-f]{64}", "", m.group(3)).strip()
        assert not rest, f"{path.name}: {m.group(1)} carries more than hashes (a marker?): {rest[:80]!r}"
        pins[canonicalize_name(m.group(1))] = (m.group(2), hashes)
    return pins


def read_in(path: Path) -> list[Requirement]:
    lines = [ln.split("#", 1)[0].strip() for ln in path.read_text().splitlines()]
    return [Requirement(ln) for ln in lines if ln]


def direct_requirements() -> list[Requirement]:
    """pyproject.toml's dependencies, its extras test and campaign, and requirements/build.in."""
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    reqs = [Requirement(r) for r in project["dependencies"]]
    for extra in ("test", "campaign"):
        reqs += [Requirement(r) for r in project["optional-dependencies"][extra]]
    return reqs + read_in(REQS / "build.in")


def test_build_in_is_the_build_system_and_the_installers():
    build_system = tomllib.loads((REPO / "pyproject.toml").read_text())["build-system"]["requires"]
    expected = {canonicalize_name(Requirement(r).name): str(Requirement(r).specifier) for r in build_system}
    expected.update({name: "" for name in INSTALLERS})
    got = {canonicalize_name(r.name): str(r.specifier) for r in read_in(REQS / "build.in")}
    assert got == expected


@pytest.mark.parametrize("python", lock_pythons())
def test_lock_pins_every_requirement_with_hashes(python):
    lock = read_lock(REQS / f"lock-py{python}.txt")
    assert lock, f"lock-py{python}.txt is empty"
    for req in direct_requirements():
        name = canonicalize_name(req.name)
        assert name in lock, f"lock-py{python}.txt lacks {req}"
        assert req.specifier.contains(lock[name][0], prereleases=True), \
            f"lock-py{python}.txt pins {name}=={lock[name][0]}, outside {req}"
    assert INSTALLERS <= set(lock), f"lock-py{python}.txt lacks an installer"
    header = (REQS / f"lock-py{python}.txt").read_text().splitlines()[1]
    assert f"Python {python}" in header, f"lock-py{python}.txt does not name its Python: {header!r}"


@pytest.mark.parametrize("python", lock_pythons())
def test_bootstrap_is_the_locks_installers(python):
    lock = read_lock(REQS / f"lock-py{python}.txt")
    bootstrap = read_lock(REQS / f"bootstrap-py{python}.txt")
    assert INSTALLERS <= set(bootstrap)
    for name, (version, hashes) in bootstrap.items():
        assert name in lock and lock[name][0] == version, \
            f"bootstrap-py{python}.txt pins {name}=={version}, the lock {lock.get(name, ('none',))[0]}"
        assert set(hashes) <= set(lock[name][1])


def test_this_environment_is_its_lock():
    python = "%d.%d" % sys.version_info[:2]
    if python not in lock_pythons():
        pytest.skip(f"no lock for Python {python}")
    lock = read_lock(REQS / f"lock-py{python}.txt")
    wrong = {}
    for name, (version, _) in lock.items():
        try:
            installed = metadata.version(name)
        except metadata.PackageNotFoundError:
            installed = None
        if installed != version:
            wrong[name] = (version, installed)
    assert not wrong, f"installed differs from lock-py{python}.txt (locked, installed): {wrong}"


def test_read_lock_rejects_a_pin_without_hash(tmp_path):
    bad = tmp_path / "lock.txt"
    bad.write_text("numpy==2.0.0 \\\n    --hash=sha256:" + "0" * 64 + "\nscipy==1.0\n")
    with pytest.raises(AssertionError, match="scipy has no sha256 hash"):
        read_lock(bad)
    bad.write_text("numpy>=2\n")
    with pytest.raises(AssertionError, match="not an exact pin"):
        read_lock(bad)


def test_ci_installs_from_nothing():
    """CI builds a fresh venv with an empty pip cache before `make test` (no cached wheel hides a step)."""
    ci = (REPO / ".ci" / "run").read_text()
    before_test = ci[: ci.index("\nmake test\n")]
    assert "\nmake clean\n" in before_test, ".ci/run does not remove .venv before make test"
    assert re.search(r'PIP_CACHE_DIR="\$\(mktemp -d\)"', before_test) and "export PIP_CACHE_DIR" in before_test
