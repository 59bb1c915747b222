"""The walls between the subpackages, checked on the real import graph.

Two independent checks: import-linter's contracts (pyproject.toml, transitive over the
static graph, including imports inside functions), and fresh interpreters whose
``sys.modules`` show what a use of one subpackage actually loads.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import vmgrasp

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = Path(vmgrasp.__file__).resolve().parent


def _lint(config: Path, cwd: Path, pythonpath: Path | None = None) -> subprocess.CompletedProcess:
    code = (
        "import sys; from importlinter.cli import lint_imports; "
        f"sys.exit(lint_imports(config_filename={str(config)!r}, no_cache=True))"
    )
    env = None if pythonpath is None else {"PYTHONPATH": str(pythonpath), "PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=cwd, env=env,
                          timeout=300)  # fmt: skip


def test_import_contracts_hold(tmp_path):
    pytest.importorskip("importlinter")
    r = _lint(ROOT / "pyproject.toml", tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "7 kept, 0 broken" in r.stdout


@pytest.mark.parametrize(
    ("module", "line", "contract"),
    [
        ("execution/world.py", "import vmgrasp.planning.force_laws", "the judge (execution) loads nothing"),
        ("execution/objects.py", "from vmgrasp.sweeps import table", "the judge (execution) loads nothing"),
        ("grasps/entry.py", "import vmgrasp.viz", "only vmgrasp.viz imports rerun"),
        ("sweeps/report.py", "import vmgrasp.cli.summary", "the library never imports the CLI"),
    ],
)
def test_a_forbidden_import_breaks_a_contract(tmp_path, module, line, contract):
    """A copy of the package with one forbidden import added (inside a function, where a
    grep of module-level imports would not look) fails its contract."""
    pytest.importorskip("importlinter")
    copy = tmp_path / "src" / "vmgrasp"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    target = copy / module
    target.write_text(target.read_text() + f"\n\ndef _scratch():\n    {line}\n")
    r = _lint(ROOT / "pyproject.toml", tmp_path, pythonpath=tmp_path / "src")
    assert r.returncode == 1, r.stdout + r.stderr
    assert "0 broken" not in r.stdout
    broken = r.stdout.split("Broken contracts")[1]
    assert contract in broken


def _loaded_after(code: str) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", code + "\nimport sys; print(' '.join(sorted(sys.modules)))"],
        capture_output=True, text=True, check=True, timeout=300, cwd=ROOT,
    )  # fmt: skip
    return set(out.stdout.split()[-1000:]) if out.stdout else set()


def _under(modules: set[str], *prefixes: str) -> set[str]:
    return {m for m in modules if any(m == p or m.startswith(p + ".") for p in prefixes)}


def test_evaluating_a_plan_file_loads_nothing_of_the_planner(plan_of, tmp_path):
    """The judge, run end to end on a plan file, never loads planning code, the registry,
    numba or rerun (a planner bug must not be able to hide in the judge)."""
    path = plan_of("sphere", 0.07).save(tmp_path / "plan.json")
    loaded = _loaded_after(
        "import vmgrasp.execution as ex, vmgrasp.plan_file as pf\n"
        f"o = ex.evaluate(pf.load_plan({str(path)!r}))\nassert o.success, o.reason"
    )
    assert "vmgrasp.execution.world" in loaded
    assert not _under(loaded, "vmgrasp.planning", "vmgrasp.grasps", "vmgrasp.sweeps", "vmgrasp.viz", "vmgrasp.cli")
    assert not _under(loaded, "numba", "rerun")


def test_planning_loads_neither_rerun_nor_the_cli():
    loaded = _loaded_after("import vmgrasp\nvmgrasp.plan(vmgrasp.FlatBox())")
    assert "vmgrasp.planning.planner" in loaded
    assert not _under(loaded, "rerun", "vmgrasp.viz", "vmgrasp.cli", "vmgrasp.execution", "vmgrasp.sweeps")


def test_plain_data_types_load_no_machinery():
    loaded = _loaded_after(
        "import vmgrasp.plan_file, vmgrasp.templates, vmgrasp.outcome, vmgrasp.trajectory, vmgrasp.params"
    )
    assert not _under(loaded, "vmgrasp.planning", "vmgrasp.execution", "vmgrasp.grasps", "numba", "rerun",
                      "matplotlib", "trimesh")  # fmt: skip


def test_source_checkout_is_the_installed_layout():
    """The design card's top-level folders are linked into the package, so the checkout
    imports like the wheel (data files and the CLI included)."""
    for name in ("cli", "models", "templates_mjcf"):
        assert (ROOT / "vmgrasp" / name / "__init__.py").is_file() or (ROOT / "vmgrasp" / name).is_dir()
    out = subprocess.run(
        [sys.executable, "-c", "import vmgrasp.resources as r, vmgrasp.cli.app; print(r.hand_model_path())"],
        capture_output=True, text=True, check=True, timeout=120, cwd=ROOT,
    )  # fmt: skip
    assert out.stdout.strip().endswith("right_hand.xml")
