"""requirements-lock.txt: the versions the committed results were measured with (README, Install)."""

import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]


def _pins() -> dict[str, Version]:
    pins = {}
    for line in (ROOT / "requirements-lock.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, _, version = line.partition("==")
            assert version, f"the lock pins exact versions, not {line!r}"
            pins[canonicalize_name(name)] = Version(version)
    return pins


def test_the_lock_pins_every_requirement_within_its_range():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    required = [Requirement(r) for r in project["dependencies"] + project["optional-dependencies"]["test"]]
    pins = _pins()
    for req in required:
        name = canonicalize_name(req.name)
        assert name in pins, f"{req.name} is required but not in requirements-lock.txt"
        assert req.specifier.contains(pins[name]), f"the lock's {req.name} {pins[name]} is outside {req.specifier}"
    assert "vmgrasp" not in pins  # the project itself is installed from the checkout
