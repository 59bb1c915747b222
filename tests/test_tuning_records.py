"""The tuning records (benchmarks/tuning/*.toml) and their runner (benchmarks/tune.py)."""

import csv
import dataclasses
import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from vmgrasp import grasps
from vmgrasp.errors import VmgraspError
from vmgrasp.sweeps.trials import Trial

ROOT = Path(__file__).resolve().parents[1]
SEARCHES = sorted((ROOT / "benchmarks" / "tuning").glob("*.toml"))
RESULTS = ROOT / "benchmarks" / "results"


def _load_script(name: str):
    """A benchmarks/ script imported as a module (benchmarks/ on the path, as when the
    script runs: some import their siblings)."""
    if str(ROOT / "benchmarks") not in sys.path:
        sys.path.append(str(ROOT / "benchmarks"))
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


tune = _load_script("tune")


def historical_pinch_trials() -> list[Trial]:
    """benchmarks/heldout_pinch.py's case construction as committed in a2c63bd (the set
    the pinch was chosen on), kept here verbatim to pin the search file to it."""
    out = []
    for size in (0.0125, 0.015, 0.0175, 0.0225, 0.025, 0.0275, 0.0325, 0.035):
        for error in (-0.01, -0.005, 0.0, 0.005, 0.01):
            thickness = round(min(max(size + error, 0.004), 0.04), 4)
            out += [Trial("size", "lateral_pinch", size, thickness, repeat=r) for r in range(2)]
        for axis, values in (("z", (-0.01, -0.005, 0.005, 0.01)), ("x", (-0.02, 0.02)), ("yaw_z", (-30, 30))):
            out += [Trial("pose", "lateral_pinch", size, size, axis=axis, value=v) for v in values]
    return out


def test_the_records_exist():
    assert {p.stem for p in SEARCHES} >= {"lateral_pinch", "power_sphere", "medium_wrap"}


@pytest.mark.parametrize("path", SEARCHES, ids=lambda p: p.stem)
def test_search_file_is_a_valid_record(path):
    search = tune.load_search(path)
    entry = grasps.get(search.grasp)
    assert search.description and search.trials
    chosen = [c for c in search.candidates if c.chosen]
    assert len(chosen) == 1 and not chosen[0].pregrasp and not chosen[0].params
    for c in search.candidates:
        assert c.note
        entry.pregrasp.replace(**c.pregrasp)
        entry.default_params().replace(**c.params)
    reported = entry.sweep.template_sizes
    assert all(min(abs(t.template_size - s) for s in reported) > 1e-6 for t in search.trials)
    lo, hi = entry.template.limits[entry.sweep.shaping_size]
    assert all(lo <= t.object_size <= hi for t in search.trials)


def test_the_pinch_record_is_the_historical_held_out_set():
    search = tune.load_search(ROOT / "benchmarks" / "tuning" / "lateral_pinch.toml")
    assert len(search.trials) == 144
    assert list(search.trials) == historical_pinch_trials()
    assert search.candidate("chosen").chosen


def test_reconstructed_sets_say_so():
    for name in ("power_sphere", "medium_wrap"):
        assert "RECONSTRUCTED" in tune.load_search(ROOT / "benchmarks" / "tuning" / f"{name}.toml").description


def _write_search(path):
    path.write_text(
        """
grasp = "power_sphere"
description = "a two-trial test search"
[cases]
templates = [0.06]
size_errors = [-0.01]
[[candidates]]
name = "chosen"
chosen = true
note = "the default"
[[candidates]]
name = "wide_gap"
note = "a neighbour"
params = { palm_gap = 0.015 }
"""
    )


@pytest.mark.parametrize(
    "change, message",
    [
        ('name = "chosen"\nchosen = true\nnote = "x"\npregrasp = { centre_x = 0.01 }', "must be the current default"),
        ('name = "a"\nnote = "x"\npregrasp = { no_such_field = 1.0 }', "no_such_field"),
        ('name = "a"\nnote = "x"\nparams = { spread = -1.0 }', "spread"),
    ],
)
def test_bad_search_files_are_refused(tmp_path, change, message):
    path = tmp_path / "bad.toml"
    path.write_text(f'grasp = "power_sphere"\n[cases]\ntemplates = [0.06]\n[[candidates]]\n{change}\n')
    with pytest.raises((tune.SearchError, VmgraspError), match=message):
        tune.load_search(path)


def test_a_reported_template_is_refused(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('grasp = "power_sphere"\n[cases]\ntemplates = [0.07]\n[[candidates]]\nname = "c"\nnote = "x"\n'
                    "chosen = true\n")  # fmt: skip
    with pytest.raises(tune.SearchError, match="reported sweep size"):
        tune.load_search(path)


def test_tune_runs_resumes_and_scores(tmp_path, capsys):
    search_file, out = tmp_path / "tiny.toml", tmp_path / "out"
    _write_search(search_file)
    assert tune.main([str(search_file), "--workers", "1", "--out", str(out)]) == 0
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [r["candidate"] for r in rows] == ["chosen", "wide_gap"]
    assert {r["trial_id"] for r in rows} == {"size/power_sphere/t0.0600/o0.0500/-+0.0000/r0/-x1.0000"}
    assert all(r["status"] in ("success", "failure", "invalid", "unstable") and r["success"] in "01" for r in rows)
    scores = (out / "scores.md").read_text()
    assert "| **chosen** |" in scores and "| wide_gap |" in scores and "the default" in scores
    assert scores in capsys.readouterr().out
    held = {r["candidate"]: r["success"] for r in rows}
    assert f"| **chosen** | {held['chosen']}/1 |" in scores

    # a torn last line is cut off; a rerun runs only what is missing
    text = (out / "results.csv").read_text()
    (out / "results.csv").write_text(text + text.splitlines()[-1][:20])
    assert tune.main([str(search_file), "--workers", "1", "--out", str(out), "--only", "chosen"]) == 0
    assert (out / "results.csv").read_text() == text
    assert "0 trials run" in capsys.readouterr().err


def test_a_refused_plan_counts_its_template_as_not_held(tmp_path):
    search_file, out = tmp_path / "refused.toml", tmp_path / "out"
    search_file.write_text(
        """
grasp = "lateral_pinch"
[cases]
templates = [0.015]
size_errors = [0.0]
pose = [{ axis = "z", values = [0.005] }]
[[candidates]]
name = "chosen"
chosen = true
note = "not run here"
[[candidates]]
name = "thumb_far"
note = "no thumb posture clears the box by 5 cm"
pregrasp = { thumb_clearance = 0.05 }
"""
    )
    assert tune.main([str(search_file), "--workers", "1", "--out", str(out), "--only", "thumb_far"]) == 0
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2 and all(r["status"] == "invalid" and r["success"] == "0" for r in rows)
    assert all("no open thumb posture clears" in r["reason"] for r in rows)
    scores = (out / "scores.md").read_text()
    assert "| thumb_far | 0/2 | 2 |" in scores and "| **chosen** | not run |" in scores


OBJECT_SEARCHES = sorted((ROOT / "benchmarks" / "tuning" / "objects").glob("*.toml"))


def _load_tune_objects():
    spec = importlib.util.spec_from_file_location("tune_objects", ROOT / "benchmarks" / "tune_objects.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("path", OBJECT_SEARCHES, ids=lambda p: p.stem)
def test_object_search_file_is_a_valid_record(path):
    import tomllib

    from vmgrasp.sweeps.placement import PlacementRules, PlanSettings

    tune_objects = _load_tune_objects()
    spec = tomllib.loads(path.read_text())
    assert spec["protocol"] in ("lift", "shake6") and isinstance(spec["seed"], int)
    chosen = [name for name, c in spec["candidate"].items() if c.get("chosen")]
    assert len(chosen) == 1
    # today's default is the chosen candidate: it changes nothing
    assert not any(spec["candidate"][chosen[0]].get(k) for k in ("rules", "params", "pregrasp"))
    for name, cand in spec["candidate"].items():
        assert isinstance(tune_objects._rules(cand.get("rules", {})), PlacementRules), name
        settings = PlanSettings(pregrasp=cand.get("pregrasp", {}), overrides=cand.get("params", {}))
        for grasp, fields in settings.overrides.items():
            grasps.get(grasp).default_params().replace(**fields)
        for grasp, fields in settings.pregrasp.items():
            grasps.get(grasp).pregrasp_from(fields)


def test_the_pipeline_search_s_synthetic_shapes_have_their_declared_sizes(tmp_path):
    tp = _load_script("tune_pipeline")
    shapes = tp.shape_objects(tmp_path)
    assert [o.name for o in shapes] == list(tp.SHAPES)
    for obj in shapes:
        shape, sizes, category = tp.SHAPES[obj.name]
        mesh = obj.mesh()
        assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-12)  # resting on the table
        if shape == "ellipsoid":
            expected = sizes
        elif shape in ("cylinder", "tapered"):
            expected = (sizes[0], sizes[0], sizes[1])
        elif shape == "box":
            expected = sizes
        elif shape == "plate":  # a plate and a block on its middle: two pieces
            length, width, thick, block, tall = sizes
            expected = (length, width, tall)
            assert len(obj.pieces) == 2
        elif shape == "paddle":  # a handle and a blade along x, overlapping by 2 mm: two pieces
            thick, width, length = sizes
            expected = (length, width, thick)
            assert len(obj.pieces) == 2
        elif shape == "hammer":  # a handle along x and a head across its end, overlapping by 2 mm: two pieces
            d, length, head = sizes
            expected = (length + d - 0.002, head, d)
            assert len(obj.pieces) == 2
        else:  # a rod lies along x
            expected = (sizes[1], sizes[0], sizes[0])
        assert mesh.extents == pytest.approx(expected, abs=0.001), obj.name
        assert obj.category == category and obj.density > 0


def test_the_pipeline_search_resumes_only_today_s_trials(tmp_path):
    """A cached trial counts when its candidate's settings and MuJoCo are today's; a row of
    other settings, another MuJoCo or an unknown candidate, and a torn last line do not."""
    import mujoco

    tp = _load_script("tune_pipeline")
    cand = next(iter(tp.CANDIDATES))
    path = tmp_path / "trials.csv"
    with path.open("w", newline="") as f:
        out = csv.writer(f)
        out.writerow(tp.COLUMNS)
        out.writerow([cand, tp._config(cand), mujoco.__version__, "ycb_lemon", 100, 1, "execution", "sphere"])
        out.writerow([cand, "0" * 16, mujoco.__version__, "ycb_lemon", 101, 1, "execution", "sphere"])
        out.writerow([cand, tp._config(cand), "3.0.0", "ycb_lemon", 102, 1, "execution", "sphere"])
        out.writerow(["no such candidate", tp._config(cand), mujoco.__version__, "ycb_lemon", 103, 0, "fit", "-"])
        f.write(f'"{cand}",{tp._config(cand)},{mujoco.__version__},ycb_lemon,104')  # torn
    done = tp._cached(path)
    assert done == {(cand, "ycb_lemon", 100): (cand, "ycb_lemon", 100, True, "execution", "sphere")}


def test_the_objects_search_s_latest_runs_still_resume_under_today_s_keys():
    """stop 39's, stop 40's, stop 43's, stop 44's and stop 45's candidates, run into
    benchmarks/results/tuning/objects_stop39/, objects_stop40/, objects_stop43/, objects_stop44/
    and objects_stop45/,
    keep their folders' keys (the candidates run before the stop's
    default changed pin the earlier rule, whose off values are left out of the key)."""
    import tomllib

    from vmgrasp.sweeps.object_run import Jitter
    from vmgrasp.sweeps.placement import PlanSettings

    search = _load_script("tune_objects")
    root = Path(__file__).resolve().parents[1]
    spec = tomllib.loads((root / "benchmarks" / "tuning" / "objects" / "placement.toml").read_text())
    tuning = root / "benchmarks" / "results" / "tuning"
    stop39 = {p.name for p in (tuning / "objects_stop39").iterdir() if p.is_dir()}
    assert len(stop39) == 11 and all("stop 39" in spec["candidate"][f.rsplit("-", 1)[0]]["note"] for f in stop39)
    stop40 = {p.name for p in (tuning / "objects_stop40").iterdir() if p.is_dir()}
    assert {f.rsplit("-", 1)[0] for f in stop40} == {"oversize_before", "section_far_before"}
    # stop 40's chosen (renamed oversize_before at stop 43) is stop 39's far share at 0.5, the same
    # rule and so the same key
    assert {f.rsplit("-", 1)[1] for f in stop40 if f.startswith("oversize_before-")} == {
        f.rsplit("-", 1)[1] for f in stop39 if f.startswith("section_far_50-")}
    stop43 = {p.name for p in (tuning / "objects_stop43").iterdir() if p.is_dir()}
    assert {f.rsplit("-", 1)[0] for f in stop43} == {"oversize_centre_before"}
    stop44 = {p.name for p in (tuning / "objects_stop44").iterdir() if p.is_dir()}
    assert {f.rsplit("-", 1)[0] for f in stop44} == {"top_sphere_from_before"}  # stop 44's chosen, renamed at 45
    stop45 = {p.name for p in (tuning / "objects_stop45").iterdir() if p.is_dir()}
    assert {f.rsplit("-", 1)[0] for f in stop45} == {"chosen", "top_sphere_from_76"}
    assert spec["candidate"]["chosen"].get("chosen")
    for folder in stop39 | stop40 | stop43 | stop44 | stop45:
        name = folder.rsplit("-", 1)[0]
        cand = spec["candidate"][name]
        settings = PlanSettings(pregrasp=cand.get("pregrasp", {}), overrides=cand.get("params", {}))
        key = search.config_key(search._rules(cand.get("rules", {})), settings, spec["protocol"], int(spec["seed"]),
                                Jitter(count=int(spec.get("jitters", 4))).count)  # fmt: skip
        assert folder == f"{name}-{key}"


def test_every_pipeline_candidate_keys_the_trials_it_recorded():
    """A field added to the settings since a candidate ran leaves its key as it was (its
    earlier value is left out of the key): the committed trials still count."""
    tp = _load_script("tune_pipeline")
    with (tp.OUT / "trials.csv").open() as f:
        recorded = {(r["candidate"], r["config"]) for r in csv.DictReader(f)}
    names = {name for name, _ in recorded}
    assert set(tp.CANDIDATES) <= names  # each run
    missing = [c for c in tp.CANDIDATES if (c, tp._config(c)) not in recorded]
    assert missing == []


def _held_trials(path: Path) -> dict[str, bool]:
    """A pipeline batch's results.csv: whether each trial (by its id) succeeded."""
    with path.open() as f:
        return {r["trial_id"]: r["success"] == "1" for r in csv.DictReader(f)}


def _pipeline_scores(tp, *names: str) -> dict[str, dict[str, int]]:
    """Per committed scores file of the pipeline search: each candidate's trials succeeded."""
    import re

    pattern = re.compile(r"^\| (.+?) \| (\d+) of \d+ \|$", re.M)
    return {name: {m[1]: int(m[2]) for m in pattern.finditer((tp.OUT / name).read_text())} for name in names}


def test_the_pipeline_search_chose_today_s_seen_sphere_cap_on_its_three_sets(tmp_path):
    """The committed scores of the seen-sphere cap (CloudFitSettings.sphere_span_cap, stop 41):
    on the tuning objects, the generated shapes and the thick flat shapes together, today's cap
    (2) has the most trials (tied with 1), and no set falls below the stop-40 default, where 1
    does on the shapes; the thick set is tune_thick_box.py's shapes, as a box and as a tool."""
    from vmgrasp.perception.cloud_fit import CloudFitSettings

    tp = _load_script("tune_pipeline")
    assert CloudFitSettings().sphere_span_cap == 2.0
    before = "the wrap moved towards its fingers for a flattened section (adopted at stop 40)"
    caps = {
        1.0: "a seen sphere over 1 x the cloud's extent gives way to the height field's",
        1.5: "a seen sphere over 1.5 x the cloud's extent gives way to the height field's",
        2.0: "a seen sphere over 2 x the cloud's extent gives way to the height field's (adopted at stop 41)",
    }
    assert tp.CANDIDATES[caps[2.0]] == tp._before_stop42(tp.PipelineSettings())
    assert tp.CANDIDATES[before].fit.sphere_span_cap == 0.0
    assert {cap: tp.CANDIDATES[name].fit.sphere_span_cap for cap, name in caps.items()} == {c: c for c in caps}
    scores = _pipeline_scores(tp, "scores.md", "scores_shapes.md", "scores_thick.md")
    total = {n: sum(s[n] for s in scores.values()) for n in (before, *caps.values())}
    assert total[caps[2.0]] == max(total.values()) > total[before]
    assert all(s[caps[2.0]] >= s[before] for s in scores.values())
    assert scores["scores_shapes.md"][caps[1.0]] < scores["scores_shapes.md"][before]
    thick = tp.set_objects("thick", tmp_path)
    assert len(thick) == 32 and {o.category for o in thick} == {"box", "tool"}


def test_the_pipeline_search_s_wide_section_for_upright_cans_too_was_measured_and_not_adopted(tmp_path):
    """The wide section for any cylinder (CloudFitSettings.wide_section_margin with
    ``wide_section_upright``, stop 41): the whole set run with 5 mm (committed beside the
    scores) holds fewer trials than the reported batch, the ContactDB mug lost; on the
    wide set the upright cans just over the limit that stop 42 added lose with every margin;
    the wide set's shapes have the declared sizes, their sections within 2 cm of the wrap's
    largest diameter."""
    import vmgrasp

    tp = _load_script("tune_pipeline")
    stop41 = "a seen sphere over 2 x the cloud's extent gives way to the height field's (adopted at stop 41)"
    margins = {
        0.003: "a seen section up to 3 mm over the wrap's largest planned at it",
        0.005: "a seen section up to 5 mm over the wrap's largest planned at it",
        0.01: "a seen section up to 10 mm over the wrap's largest planned at it",
    }
    assert tp.CANDIDATES[stop41].fit.wide_section_margin == 0.0
    for m, n in margins.items():
        assert (tp.CANDIDATES[n].fit.wide_section_margin, tp.CANDIDATES[n].fit.wide_section_upright) == (m, True)
    wide = _pipeline_scores(tp, "scores_wide.md")["scores_wide.md"]
    assert all(wide[n] <= wide[stop41] for n in margins.values())

    with_margin = _held_trials(tp.OUT / "wide_section_5mm_all" / "results.csv")
    reported = _held_trials(RESULTS / "pipeline_all" / "results.csv")
    assert set(with_margin) == set(reported) and sum(with_margin.values()) < sum(reported.values())
    mug = [k for k in reported if k.startswith("cdb_mug/")]
    assert sum(reported[k] for k in mug) == 5 and not any(with_margin[k] for k in mug)
    shapes = tp.set_objects("wide", tmp_path)
    assert [o.name for o in shapes] == list(tp.WIDE)
    for obj in shapes:
        shape, sizes, _ = tp.WIDE[obj.name]
        extents = sorted(obj.mesh().extents)
        assert extents == pytest.approx(sorted(sizes if len(sizes) == 3 else (sizes[0], sizes[0], sizes[1])), abs=1e-3)
        cylinder = vmgrasp.fit_template(obj.mesh()).candidate("cylinder")
        assert abs(cylinder.sizes["diameter"] - 0.085) < 0.02


def test_the_pipeline_search_chose_today_s_lying_wide_section_on_its_five_sets(tmp_path):
    """The wide section for a lying cylinder only (CloudFitSettings.wide_section_margin 10 mm,
    ``wide_section_upright`` False; stop 42): over the pipeline search's five sets it holds the
    most trials of the stop-42 candidates, and no set falls below stop 41's default; a seen
    handle's centre of mass 1.5 cm behind the edge before 1 cm (PipelineSettings.seen_com_fallbacks)
    holds one trial more on the new set of lying screwdrivers only, and the whole set run with
    it (committed beside the scores) holds fewer trials than the reported batch, so it stays off;
    the screwdrivers are two tool pieces each, fitted by their handle."""
    import vmgrasp
    from vmgrasp.perception.cloud_fit import CloudFitSettings

    tp = _load_script("tune_pipeline")
    fit = CloudFitSettings()
    assert (fit.wide_section_margin, fit.wide_section_upright) == (0.01, False)
    stop42 = "a lying seen section up to 10 mm over the wrap's largest planned at it (adopted at stop 42)"
    assert tp.PipelineSettings().seen_com_fallbacks == (0.01,)
    stop41 = "a seen sphere over 2 x the cloud's extent gives way to the height field's (adopted at stop 41)"
    lying5 = "a lying seen section up to 5 mm over the wrap's largest planned at it"
    com = {
        0.015: "a seen centre of mass 1.5 cm behind the edge before 1 cm",
        0.02: "a seen centre of mass 2 cm behind the edge before 1 cm",
    }
    assert tp.CANDIDATES[stop42] == tp._before_stop43(tp.PipelineSettings()) == tp._wide_section(0.01, upright=False)
    assert tp.CANDIDATES[stop41].fit.wide_section_margin == 0.0
    assert {m: tp.CANDIDATES[n].seen_com_fallbacks for m, n in com.items()} == {m: (m, 0.01) for m in com}
    files = ("scores.md", "scores_shapes.md", "scores_thick.md", "scores_wide.md", "scores_handles.md")
    scores = _pipeline_scores(tp, *files)
    total = {n: sum(s[n] for s in scores.values()) for n in (stop41, lying5, stop42, *com.values())}
    assert total[stop42] == max(total.values()) > total[stop41]
    assert all(s[stop42] >= s[stop41] for s in scores.values())
    handles = scores["scores_handles.md"]
    assert handles[com[0.015]] == handles[stop41] + 1 and handles[com[0.02]] == handles[stop41]
    assert all(s[c] == s[stop41] for name, s in scores.items() if name != "scores_handles.md" for c in com.values())

    with_com = _held_trials(tp.OUT / "seen_com_1.5cm_all" / "results.csv")
    reported = _held_trials(RESULTS / "pipeline_all" / "results.csv")
    assert set(with_com) == set(reported) and sum(with_com.values()) < sum(reported.values())
    screwdriver = [k for k in reported if k.startswith("ycb_flat_screwdriver/")]
    assert sum(with_com[k] for k in screwdriver) > sum(reported[k] for k in screwdriver)
    shapes = tp.set_objects("handles", tmp_path)
    assert [o.name for o in shapes] == list(tp.HANDLES)
    for obj in shapes:
        d, length, ds, shaft = tp.HANDLES[obj.name]
        assert len(obj.pieces) == 2 and obj.category == "tool"
        assert sorted(obj.mesh().extents) == pytest.approx(sorted((d, d, length + shaft)), abs=1e-3)
        cylinder = vmgrasp.fit_template(obj.mesh()).best
        assert cylinder.kind == "cylinder" and cylinder.sizes["diameter"] == pytest.approx(d, abs=0.001)


def test_the_oversize_sphere_was_chosen_on_generated_shapes_through_the_mesh_and_the_camera(tmp_path):
    """PlacementRules.oversize_sphere (15 mm, stop 43): on the generated balls, spheroids and jars
    just over the power sphere's largest (benchmarks/tune_oversize_sphere.py), with the mesh's fit
    it holds the most trials of stop 43's candidates (tied with 10 mm) and more than off; through
    the camera (the pipeline search's oversize set) the most of them; on the pipeline search's
    other five sets it holds what stop 42's default does; the shapes are as declared, with their
    masses. Stop 43's candidates pin stop 44's centre at the registry's."""
    import re

    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_oversize_sphere")
    pinned = _load_script("pinned")
    chosen = "up to 15 mm over (chosen at stop 43)"
    assert PlacementRules().oversize_sphere == search.CANDIDATES[chosen]["oversize_sphere"] == 0.015
    assert search.CANDIDATES[chosen] == {"oversize_sphere": 0.015, **pinned.STOP44_PINNED}
    assert pinned.STOP44_PINNED == {"oversize_centre_height": 0.0}
    text = (RESULTS / "tuning" / "oversize_sphere" / "scores.md").read_text()
    trials = {m[1]: int(m[2]) for m in re.finditer(r"^\| (.+?) \|.* \| (\d+) of 50 \|$", text, re.M)}
    assert set(trials) == set(search.CANDIDATES)
    stop43 = {c: n for c, n in trials.items() if search.CANDIDATES[c].get("oversize_centre_height") == 0.0}
    assert len(stop43) == 5
    off = "off (not tried: too large for the hand)"
    assert trials[chosen] == max(stop43.values()) > trials[off]

    tp = _load_script("tune_pipeline")
    stop42 = "a lying seen section up to 10 mm over the wrap's largest planned at it (adopted at stop 42)"
    adopted = "a sphere up to 15 mm over the power sphere's largest planned at it (adopted at stop 43)"
    assert tp.CANDIDATES[adopted] == tp._before_stop44(tp.PipelineSettings()) == tp._oversize_sphere(0.015)
    assert tp.CANDIDATES[adopted].rules.oversize_centre_height == 0.0
    assert tp.CANDIDATES[stop42].rules.oversize_sphere == 0.0
    files = ("scores.md", "scores_shapes.md", "scores_thick.md", "scores_wide.md", "scores_handles.md")
    scores = _pipeline_scores(tp, *files, "scores_oversize.md")
    assert all(scores[f][adopted] == scores[f][stop42] for f in files)
    oversize = scores["scores_oversize.md"]
    camera43 = {c: n for c, n in oversize.items() if tp.CANDIDATES[c].rules.oversize_centre_height == 0.0}
    assert oversize[adopted] == max(camera43.values()) > oversize[stop42]
    # the sphere tried after every candidate within the hand's sizes ties with the mesh's fit and
    # loses most of the gain through the camera, where one view often sees such a ball's top
    # as a wide can's, under 12 cm
    last = "up to 15 mm over, after every candidate within the hand's sizes"
    assert search.CANDIDATES[last] == {"oversize_sphere": 0.015, "oversize_sphere_ranked": False,
                                       **pinned.STOP44_PINNED}  # fmt: skip
    assert PlacementRules().oversize_sphere_ranked
    assert trials[last] == trials[chosen]
    camera_last = next(c for c in tp.CANDIDATES if c.endswith("after every candidate within the hand's sizes"))
    assert not tp.CANDIDATES[camera_last].rules.oversize_sphere_ranked
    assert oversize[camera_last] < oversize[adopted] - 10

    shapes = tp.set_objects("oversize", tmp_path)
    assert len(shapes) == len(search.SHAPES)
    for obj, (kind, sizes, mass, category) in zip(shapes, search.SHAPES.values(), strict=True):
        mesh = obj.mesh()
        extents = sizes if kind == "spheroid" else (sizes[0], sizes[0], sizes[1])
        np.testing.assert_allclose(mesh.extents, extents, atol=0.002)
        assert obj.mass == mass and obj.category == category and mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-9)


def test_the_oversize_sphere_s_centre_was_chosen_on_the_same_shapes_through_the_mesh_and_the_camera():
    """PlacementRules.oversize_centre_height (8.75 cm, stop 44): on the oversize shapes it holds the
    most trials of every candidate with the mesh's fit and through the camera, more than stop 43's
    registry centre with the mesh's fit; on the pipeline search's other five sets it holds what stop
    43's default does."""
    import re

    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_oversize_sphere")
    chosen = "up to 15 mm over, its centre 8.75 cm along the fingers (chosen)"
    assert PlacementRules().oversize_centre_height == search.CANDIDATES[chosen]["oversize_centre_height"] == 0.0875
    text = (RESULTS / "tuning" / "oversize_sphere" / "scores.md").read_text()
    trials = {m[1]: int(m[2]) for m in re.finditer(r"^\| (.+?) \|.* \| (\d+) of 50 \|$", text, re.M)}
    assert trials[chosen] == max(trials.values()) > trials["up to 15 mm over (chosen at stop 43)"]
    centres = [c for c in search.CANDIDATES if "its centre" in c]
    assert len(centres) == 4 and all(trials[c] > trials["up to 15 mm over (chosen at stop 43)"] for c in centres)

    tp = _load_script("tune_pipeline")
    adopted43 = "a sphere up to 15 mm over the power sphere's largest planned at it (adopted at stop 43)"
    adopted44 = "an oversize sphere's centre 8.75 cm along the fingers (adopted at stop 44)"
    assert tp.CANDIDATES[adopted44] == tp._before_stop45(tp.PipelineSettings()) == tp._oversize_centre(0.0875)
    files = ("scores.md", "scores_shapes.md", "scores_thick.md", "scores_wide.md", "scores_handles.md")
    scores = _pipeline_scores(tp, *files, "scores_oversize.md")
    assert all(scores[f][adopted44] == scores[f][adopted43] for f in files)
    oversize = scores["scores_oversize.md"]
    centres = [c for c in oversize if "centre" in c and "along the fingers" in c]
    assert max(oversize[c] for c in centres) == oversize[adopted44] >= oversize[adopted43]


def test_the_thick_box_rule_s_sphere_s_own_centre_was_searched_and_not_adopted():
    """PlacementRules.thick_box_centre_height (stop 44, off): on the generated thick flat shapes
    (benchmarks/tune_thick_centre.py) no centre holds more trials or more shapes than the small
    ball's 11 cm, which reproduces the thick-box search's chosen score."""
    import re

    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_thick_centre")
    before = "as a small ball, 11 cm (before)"
    assert PlacementRules().thick_box_centre_height == search.CANDIDATES[before] == 0.0
    rows = re.findall(r"^\| (.+?) \|.* \| (\d+) of 35 \| (\d+) of 175 \|$",
                      (RESULTS / "tuning" / "thick_centre" / "scores.md").read_text(), re.M)  # fmt: skip
    held = {name: (int(shapes), int(n)) for name, shapes, n in rows}
    assert set(held) == set(search.CANDIDATES)
    assert all(held[c] <= held[before] for c in held)
    thick = re.findall(r"^\| 2\.5 cm, sphere under 8 cm \(chosen\) \|.* \| (\d+) of 35 \| (\d+) of 175 \|$",
                       (RESULTS / "tuning" / "thick_box" / "scores.md").read_text(), re.M)  # fmt: skip
    assert [tuple(map(int, t)) for t in thick] == [held[before]]


def test_the_large_sphere_search_chooses_today_s_threshold_on_generated_balls(tmp_path):
    from vmgrasp.objects import fit_template, load
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_large_sphere")
    chosen = [v for k, v in search.CANDIDATES.items() if k.endswith("(chosen)")]
    assert chosen == [PlacementRules().large_sphere]
    # the balls are the script's own meshes, resting on the table at their declared sizes
    ball = load(search.ball(tmp_path, 0.09))
    assert ball.mesh().bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    fitted = fit_template(ball.mesh()).best
    assert fitted.kind == "sphere" and fitted.template().diameter == pytest.approx(0.09, abs=0.001)


def test_the_lying_cylinder_search_chooses_today_s_rules_on_generated_cylinders(tmp_path):
    import dataclasses

    from vmgrasp.objects import fit_template, load
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_lying_cylinder")
    chosen = [v for k, v in search.CANDIDATES.items() if k.endswith("(chosen)")]
    assert len(chosen) == 1 and dataclasses.replace(PlacementRules(), **chosen[0]) == PlacementRules()
    # the candidate before is today's rule with its three changes undone
    assert search.CANDIDATES[next(iter(search.CANDIDATES))] == {
        "lying_shift": 0.0, "lying_edge_diameter": math.inf, "lying_thumb_inward": False}  # fmt: skip
    # the cylinders are the script's own meshes, lying on the table at their declared sizes
    rod = load(search.lying_cylinder(tmp_path, 0.05, 0.16))
    assert rod.mesh().bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    fitted = fit_template(rod.mesh()).best
    assert fitted.kind == "cylinder"
    assert fitted.template().diameter == pytest.approx(0.05, abs=0.001)
    assert fitted.template().height == pytest.approx(0.16, abs=0.002)
    assert abs(fitted.template().pose.rotation[1, 2]) == pytest.approx(1.0, abs=1e-3)  # its axis along y


def test_the_standing_box_search_chooses_today_s_rule_on_generated_standing_boxes(tmp_path):
    import dataclasses

    from vmgrasp.objects import fit_template
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_standing_box")
    chosen = [v for k, v in search.CANDIDATES.items() if k.endswith("(chosen)")]
    assert len(chosen) == 1 and dataclasses.replace(PlacementRules(), **chosen[0]) == PlacementRules()
    # the boxes are the script's own meshes, standing on the table at their declared sizes
    box = search.upright_box(tmp_path, "box", 0.08, 0.04, 0.15)
    assert box.mesh().bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    assert sorted(box.mesh().extents) == pytest.approx([0.04, 0.08, 0.15], abs=1e-9)
    fitted = fit_template(box.mesh())
    assert fitted.best.kind == "box" and fitted.candidate("cylinder").graspable
    assert abs(fitted.candidate("cylinder").template().pose.rotation[2, 2]) == pytest.approx(1.0, abs=1e-3)


def test_the_clearance_search_pins_the_rules_it_was_run_with_and_its_mugs_have_handles(tmp_path):
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_clearance")
    assert search.CANDIDATES["first that clears (today)"] == PlacementRules().preferred_clearance == 0.0
    # run before those rules (stop 34's wrapped boxes, stop 37's open thumb, stop 38's thick flat
    # box, stop 40's wrap moved for a flattened section, stop 43's oversize sphere, stop 45's top sphere)
    assert search.PINNED == {"standing_box_wrap": False, "long_box_ratio": 0.0, "jitter_shift": 0.0, "jitter_yaw": 0.0,
                             "jitter_thumb": 0.0, "thick_box_sphere": 0.0, "section_far_share": 0.0,
                             "oversize_sphere": 0.0, "top_sphere_from": 0.0, "top_sphere_tilts": ()}
    mug = search.mug(tmp_path, "mug", 0.075, 0.09, 0.03)
    mesh = mug.mesh()
    assert len(mug.pieces) == 4 and mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    # the body's 7.5 cm and the handle's 3 cm beyond it along +x
    assert mesh.bounds[1][0] == pytest.approx(0.0375 + 0.03, abs=1e-6)
    assert mesh.bounds[0][0] == pytest.approx(-0.0375, abs=1e-3)


def test_the_long_box_search_chooses_today_s_ratio_on_generated_flat_bars(tmp_path):
    from vmgrasp.objects import fit_template
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_long_box")
    chosen = [v for k, v in search.CANDIDATES.items() if k.endswith("(chosen)")]
    assert chosen == [PlacementRules().long_box_ratio]
    assert search.CANDIDATES["off: the end pinched first (before)"] == 0.0
    # the bars are the script's own meshes, lying flat at their declared sizes, at each category's density
    bar = search.flat_bar(tmp_path, "bar", 0.20, 0.04, 0.01, category="box")
    assert bar.category == "box" and bar.density == 400.0
    assert bar.mesh().bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    assert list(bar.mesh().extents) == pytest.approx([0.20, 0.04, 0.01], abs=1e-9)
    fitted = fit_template(bar.mesh())
    assert fitted.best.kind == "box" and fitted.best.sizes["length"] == pytest.approx(0.20, abs=1e-3)
    assert fitted.candidate("cylinder").graspable
    assert search.flat_bar(tmp_path, "t", 0.1, 0.03, 0.01).category == "tool"
    assert search.CATEGORIES == ("tool", "box")


def test_the_thin_handle_search_chooses_today_s_fit_on_generated_handles(tmp_path):
    from vmgrasp.objects import fit, fit_template

    search = _load_script("tune_thin_handle")
    chosen = [v for k, v in search.CANDIDATES.items() if k.endswith("(chosen)")]
    assert chosen == [(fit.THIN_HANDLE, fit.THIN_ROD)]
    assert search.CANDIDATES["off: the thick part first (before)"] == (0.0, False)
    # the handles are the script's own meshes, lying on the table at their declared sizes
    brush = search.handle(tmp_path, "b", "bar", (0.13, 0.011, 0.010), (0.035, 0.014, 0.022))
    mesh = brush.mesh()
    assert len(brush.pieces) == 2 and brush.category == "tool"
    assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    assert list(mesh.extents) == pytest.approx([0.13, 0.014, 0.022], abs=1e-9)
    rod = search.handle(tmp_path, "r", "rod", (0.16, 0.01), None).mesh()
    assert list(rod.extents) == pytest.approx([0.16, 0.01, 0.01], abs=2e-4)
    assert rod.bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    # the candidates patch the fit: off, the brush is a flat box; chosen, a cylinder along its handle
    fits = search.fits_under([brush])
    assert fits["off: the thick part first (before)"][0][0][0] == "box"
    assert fits["4 mm, plain rods too (chosen)"][0][0] == ("cylinder", (0.015, pytest.approx(0.09, abs=0.01)))
    assert fit_template(mesh).best.kind == "cylinder"  # the patch is undone


def test_the_long_box_span_search_keeps_today_s_rule_and_its_shapes_are_as_declared(tmp_path):
    from vmgrasp.objects import fit_template
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_long_box_span")
    today = PlacementRules()
    assert search.CANDIDATES["ratio 2, any span (today, kept)"] == (today.long_box_ratio, today.long_box_span)
    assert today.long_box_span == 0.0  # compared, not adopted
    dome = search.flat_shape(tmp_path, "dome", *search.SHAPES["dome 11.5 x 6.5 x 4 cm"]).mesh()
    assert list(dome.extents) == pytest.approx([0.115, 0.065, 0.04], abs=1e-3)
    assert dome.bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    plate = search.flat_shape(tmp_path, "plate", *search.SHAPES["plate 15 x 9 x 1 cm, 6 x 4.5 x 3 cm block"])
    assert len(plate.pieces) == 2 and list(plate.mesh().extents) == pytest.approx([0.15, 0.09, 0.039], abs=1e-3)
    # the block is what the fit's cylinder takes: under half the plate's length, so a span of 0.5 refuses it
    fitted = fit_template(plate.mesh())
    cyl, box = fitted.candidate("cylinder"), fitted.candidate("box")
    assert cyl.graspable and cyl.sizes["height"] < 0.5 * box.sizes["length"]
    from vmgrasp.poses import Pose
    from vmgrasp.sweeps.placement import placement_candidates

    assert placement_candidates(fitted, Pose(), PlacementRules(long_box_ratio=1.5))[0].kind == "cylinder"
    spanned = PlacementRules(long_box_ratio=1.5, long_box_span=0.5)
    assert placement_candidates(fitted, Pose(), spanned)[0].kind == "box"


def test_the_wrap_thumb_sync_search_chose_today_s_wrap_and_its_shapes_are_as_declared(tmp_path):
    search = _load_script("tune_wrap_thumb_sync")
    today = grasps.get("medium_wrap").default_params().thumb_sync
    assert search.CANDIDATES["1 (with the first finger, as the power sphere; chosen at stop 36)"] == today == 1.0
    tool = search.screwdriver(tmp_path, "sd", 0.03, 0.09, 0.007, 0.12)
    mesh = tool.mesh()
    assert len(tool.pieces) == 2 and tool.category == "tool" and mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    assert list(mesh.extents) == pytest.approx([0.09 + 0.12, 0.03, 0.03], abs=1e-3)
    box = search.tall_box(tmp_path, "tall", (0.09, 0.045, 0.17), "bottle")
    assert box.category == "bottle" and box.density == 700.0
    assert list(box.mesh().extents) == pytest.approx([0.09, 0.045, 0.17], abs=1e-9)


def test_the_subset_reach_check_finds_what_a_template_order_change_reaches():
    check = _load_script("subset_reach")
    # a wide can's top as a sphere (stop 32) reaches the subset's master chef can
    found = check.reach(check.SEARCH, {"top_sphere": False})
    assert ("chosen", "ycb_master_chef_can") in found
    # stop 34's template-order rules reach no subset object, under any candidate
    assert check.reach(check.SEARCH, {"standing_box_wrap": False, "long_box_ratio": 0.0}) == []
    # a change of the fit's constants: none of the subset has a thin handle (stop 35) ...
    assert check.reach(check.SEARCH, {"fit.THIN_HANDLE": 0.0, "fit.THIN_ROD": False}) == []
    # ... while a fit that calls far less isotropic objects spheres reaches some
    found = check.reach(check.SEARCH, {"fit.ISOTROPY_RATIO": 100.0})
    assert "ycb_potted_meat_can" in {name for _, name in found}


def test_the_jitter_clearance_search_keeps_today_s_rule_on_the_clearance_search_s_shapes(tmp_path):
    from vmgrasp.sweeps.object_run import Jitter
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_jitter_clearance")
    # the search as it ran at stop 36: searching past, the registry's thumb; the stop-37 default does neither
    assert search.PINNED == {"jitter_search": True, "jitter_thumb": 0.0, "thick_box_sphere": 0.0,
                             "section_far_share": 0.0, "oversize_sphere": 0.0, "top_sphere_from": 0.0,
                             "top_sphere_tilts": ()}
    today = PlacementRules()
    assert not today.jitter_search and today.jitter_thumb > 0
    assert search.CANDIDATES["off: the nominal pose alone (stop 36)"] == (0, 0)
    jitter = Jitter()
    assert search.CANDIDATES["1 cm, 15 deg (the trials' jitter)"] == (jitter.shift, jitter.yaw) == (0.01, 15.0)
    shapes = search.clearance_shapes(tmp_path)
    clearance = _load_script("tune_clearance")
    assert len(shapes) == 39
    slug = _load_script("tune_pipeline").slug
    assert {o.name for o in shapes} >= {slug(n) for n in (*clearance.MUGS, *clearance.UPRIGHT_BOXES)}
    scores = (RESULTS / "tuning" / "jitter_clearance" / "scores.md").read_text()
    assert all(o.name in scores for o in shapes)


def test_the_thumb_open_search_chose_today_s_rule_and_its_before_is_the_rule_before():
    """benchmarks/tune_thumb_open.py: its adopted candidate is today's placement rule (the
    trials' error as the corners, the approach chosen at the nominal pose, the thumb 0.3 rad
    further out where they need it); its "before" turns every part of that off; its
    scores are committed for every candidate."""
    from vmgrasp.sweeps.object_run import Jitter
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_thumb_open")
    today = PlacementRules()
    # run at stop 37, before stop 38's thick flat box rule, stop 40's wrap move, stop 43's oversize
    # sphere and stop 45's top sphere, which it pins off
    assert search.CANDIDATES["0.3 rad further out where the corners need it (adopted)"] == dataclasses.replace(
        today, thick_box_sphere=0.0, section_far_share=0.0, oversize_sphere=0.0, top_sphere_from=0.0,
        top_sphere_tilts=())
    assert (today.jitter_shift, today.jitter_yaw) == (Jitter().shift, Jitter().yaw)
    assert (today.jitter_search, today.jitter_thumb) == (False, 0.3)
    before = search.CANDIDATES["the registry's (wrap THJ5 -0.7, sphere -0.4; before stop 37)"]
    assert (before.jitter_shift, before.jitter_yaw, before.jitter_thumb) == (0, 0, 0)
    wrap = grasps.get("medium_wrap").pregrasp.open_posture
    assert {k: v for k, v in wrap.items() if k != "rh_THJ5"} == search.WRAP and wrap["rh_THJ5"] == -0.7
    scores = (RESULTS / "tuning" / "thumb_open" / "scores.md").read_text()
    assert all(f"| {name} |" in scores for name in search.CANDIDATES)


def test_the_thick_box_search_chose_today_s_rule_and_its_shapes_are_as_declared(tmp_path):
    from vmgrasp.objects import fit_template
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_thick_box")
    today = PlacementRules()
    chosen = [v for k, v in search.CANDIDATES.items() if k.endswith("(chosen)")]
    assert chosen == [(today.thick_box_sphere, today.thick_box_sphere_below, today.thick_box_sphere_least)]
    assert chosen == [(0.025, 0.08, 0.0)]
    assert search.CANDIDATES["off: the pinch first (before)"][0] == 0.0
    floors = [v for k, v in search.CANDIDATES.items() if ", at least " in k]
    assert [least for _, _, least in floors] == [0.05, 0.055, 0.06, 0.065]
    assert all(v[:2] == chosen[0][:2] for v in floors)
    # the shapes are the script's own meshes, lying flat at their declared sizes
    puck = search.thick_shape(tmp_path, "puck", "puck", 0.065, 0.065, 0.03, "tool")
    assert puck.category == "tool" and puck.density == 1200.0
    assert puck.mesh().bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    assert list(puck.mesh().extents) == pytest.approx([0.065, 0.065, 0.03], abs=1e-3)
    soap = search.thick_shape(tmp_path, "soap", "ellipsoid", 0.085, 0.075, 0.033, "box")
    assert list(soap.mesh().extents) == pytest.approx([0.085, 0.075, 0.033], abs=1e-3)
    assert fit_template(puck.mesh()).best.kind == "box"
    # a candidate that orders the placement candidates alike is not rerun: the order is what differs
    box = search.thick_shape(tmp_path, "box", "box", 0.07, 0.055, 0.03, "box")
    off, on = PlacementRules(thick_box_sphere=0.0), PlacementRules()
    assert search.order(box, off)[0][0] == "box" and search.order(box, on)[0][0] == "sphere"
    assert search.order(box, PlacementRules(thick_box_sphere=0.035)) == search.order(box, off)
    # its 6.3 cm sphere is enlarged only by a floor above it
    assert search.order(box, PlacementRules(thick_box_sphere_least=0.06)) == search.order(box, on)
    grown = search.order(box, PlacementRules(thick_box_sphere_least=0.065))[0]
    assert grown == ("sphere", "", repr({"diameter": 0.065}))
    scores = (RESULTS / "tuning" / "thick_box" / "scores.md").read_text()
    assert all(f"| {name} |" in scores for name in search.CANDIDATES)


def test_the_section_width_search_chose_today_s_far_share_and_its_shapes_are_as_declared(tmp_path):
    from vmgrasp.objects import fit_template
    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_section_width")
    assert search.CANDIDATES["the depth alone, centred (stop 39's rule)"] == {}
    assert search.STOP40_PINNED == {"section_far_share": 0.0}  # under every candidate that does not set it
    today = PlacementRules()
    assert today.section_width_share == 0.0
    assert today.section_far_share == search.CANDIDATES["moved half of it"]["section_far_share"] == 0.5
    widths = [c["section_width_share"] for c in search.CANDIDATES.values() if "section_width_share" in c]
    fars = [c["section_far_share"] for c in search.CANDIDATES.values() if "section_far_share" in c]
    assert widths == sorted(widths) and fars == sorted(fars) and len(widths) + len(fars) + 1 == len(search.CANDIDATES)
    # the shapes are the script's own meshes, standing on the table at their declared sizes
    bottle = search.upright_shape(tmp_path, "bottle", "ellipse", 0.08, 0.05, 0.15)
    assert bottle.category == "bottle" and bottle.density == 700.0
    assert bottle.mesh().bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    assert list(bottle.mesh().extents) == pytest.approx([0.08, 0.05, 0.15], abs=1e-3)
    assert fit_template(bottle.mesh()).best.kind == "cylinder"
    box = search.upright_shape(tmp_path, "box", "box", 0.09, 0.04, 0.17)
    assert box.category == "box" and list(box.mesh().extents) == pytest.approx([0.09, 0.04, 0.17], abs=1e-9)
    mug = search.upright_shape(tmp_path, "mug", "mug", 0.07, 0.07, 0.09)  # its handle reaches out along +x
    assert mug.category == "mug" and mug.density == 1000.0 and len(mug.pieces) == 4
    assert list(mug.mesh().extents) == pytest.approx([0.07 + search.HANDLE_REACH, 0.07, 0.09], abs=1e-3)
    assert fit_template(mug.mesh()).best.kind == "cylinder"
    scores = (RESULTS / "tuning" / "section_width" / "scores.md").read_text()
    assert all(f"| {name} |" in scores for name in search.CANDIDATES)
    # the adopted share holds the most trials among the candidates holding the most shapes
    rows = {cells[0]: (int(cells[-2].split(" of ")[0]), int(cells[-1].split(" of ")[0]))
            for line in scores.splitlines() if line.startswith("| ") and " of 22 |" in line
            for cells in [[c.strip() for c in line.strip("|").split("|")]]}  # fmt: skip
    assert set(rows) == set(search.CANDIDATES) and max(rows.values()) == rows["moved half of it"] == (19, 96)
    # at a filled bottle's 1000 kg/m^3 every shape is heavier, and the adopted share holds fewer
    # of its trials than the centred wrap (measured after adopting it: recorded, not tuned on)
    heavy = search.at_density(bottle, 1000.0)
    assert bottle.mass is None and heavy.density == pytest.approx(1000.0)
    assert heavy.mass == pytest.approx(1000.0 * math.pi * 0.04 * 0.025 * 0.15, rel=0.01)  # the 8 x 5 x 15 cm prism
    dense = (RESULTS / "tuning" / "section_width" / "scores_density_1000.md").read_text()
    assert "--density 1000" in dense and all(f"| {name} |" in dense for name in search.CANDIDATES)
    trials = {cells[0]: int(cells[-1].split(" of ")[0])
              for line in dense.splitlines() if line.startswith("| ") and " of 22 |" in line
              for cells in [[c.strip() for c in line.strip("|").split("|")]]}  # fmt: skip
    assert trials["moved half of it"] < trials["the depth alone, centred (stop 39's rule)"]


def test_placement_reach_finds_the_mustard_bottle_moved_to_its_next_heading_and_not_the_apple():
    """Stop 40's far share, compared with it off: the mustard bottle's wrap across its 5.8 cm
    depth, moved towards the fingers, no longer clears the open hand, and the next heading
    (45 deg round, 6.8 cm across) is taken; the apple, a ball from above, is not reached."""
    reach = _load_script("placement_reach")
    found = reach.reach(["ycb_mustard_bottle", "ycb_apple"], {"section_far_share": 0.0})
    assert [name for name, _, _ in found] == ["ycb_mustard_bottle"]
    _, today, centred = found[0]
    assert today.approach == centred.approach == "side"
    assert centred.template.diameter == pytest.approx(0.058, abs=1e-3)
    assert today.template.diameter == pytest.approx(0.068, abs=1e-3)
    axis = np.asarray(today.template.pose.rotation)[:, 2]
    turn = np.degrees(np.arccos(np.clip(np.asarray(today.template.pose.rotation)[:, 0]
                                        @ np.asarray(centred.template.pose.rotation)[:, 0], -1, 1)))  # fmt: skip
    assert abs(axis[2]) == pytest.approx(1.0, abs=1e-3) and turn == pytest.approx(45.0, abs=1.0)


def test_placement_reach_finds_a_change_of_the_placement_s_own_pre_grasp():
    """Stop 44's oversize centre, compared with it off: the pitcher's 12 cm top sphere keeps its
    template and approach, and only its own pre-grasp (the centre along the fingers) differs,
    which placement_reach now counts and prints."""
    reach = _load_script("placement_reach")
    found = reach.reach(["ycb_pitcher_base"], {"oversize_centre_height": 0.0})
    assert [name for name, _, _ in found] == ["ycb_pitcher_base"]
    _, today, before = found[0]
    assert (today.template, today.approach, today.support) == (before.template, before.approach, before.support)
    assert today.pregrasp["centre_height"] == 0.0875 and "centre_height" not in before.pregrasp
    assert "'centre_height': 0.0875" in reach._line(today) and "centre_height" not in reach._line(before)


def test_the_unseen_shapes_are_drawn_as_a_user_s_folder_and_their_record_matches_its_runs(tmp_path):
    """benchmarks/unseen_shapes.py: one shape of each family, drawn from the seed, loads as a
    user's folder with the manifest's categories and fits as its kind should; the committed
    shapes.md totals are its results.csv's (seeds 2027, 2028 and 2029, lift and shake6)."""
    from vmgrasp.objects import fit_template, load_set

    unseen = _load_script("unseen_shapes")
    drawn = unseen.draw(tmp_path, 2027, 1)
    assert [d["family"] for d in drawn] == list(unseen.FAMILIES)
    loaded = {o.name: o for o in load_set(tmp_path)}
    expected = {"can": "cylinder", "bottle": "cylinder", "fruit": "sphere", "handle": "cylinder",
                "hammer": "cylinder", "flat_box": "box"}  # fmt: skip
    for d in drawn:
        obj = loaded[d["name"]]
        assert obj.category == unseen.FAMILIES[d["family"]][1] and obj.mass is None
        if d["family"] in expected:
            assert fit_template(obj.mesh()).best.kind == expected[d["family"]], d
        if d["family"] == "can":  # the drawn diameter, turned and put on the table
            assert fit_template(obj.mesh()).best.sizes["diameter"] == pytest.approx(d["sizes"]["diameter"], abs=1e-3)
    runs = (("unseen_shapes", 87, 429), ("unseen_shapes_shake6", 72, 345),  # seed 2027, rerun at stop 45
            ("unseen_shapes_2028", 88, 433), ("unseen_shapes_2028_shake6", 73, 347),  # rerun from 7 cm
            ("unseen_shapes_2029", 88, 428), ("unseen_shapes_2029_shake6", 73, 357))  # fmt: skip
    for folder, held, trials in runs:
        rows = list(csv.DictReader((RESULTS / folder / "results.csv").open(newline="")))
        by = {}
        for r in rows:
            by.setdefault(r["object"], []).append(int(r["success"]))
        assert len(by) == 100 and all(len(v) == 5 for v in by.values())
        assert (sum(2 * sum(v) > len(v) for v in by.values()), sum(map(sum, by.values()))) == (held, trials)
        record = (RESULTS / folder / "shapes.md").read_text()
        assert f"| **all** | | **{held} of 100** | **{trials} of 500** |" in record


def test_the_top_sphere_from_search_chose_today_s_rule_on_its_generated_cylinders():
    """PlacementRules.top_sphere_tilts (stop 45) is the chosen candidate's of
    benchmarks/tune_top_sphere_from.py, whose committed totals give it the most DEV trials (tied
    with 7.2 cm, which no DEV cylinder tells apart: they are drawn 7.6-8.5 cm wide) and no fewer
    guard trials than off; the tilts alone change no DEV shape. Its threshold, 7.6 cm, was
    lowered to today's 7 cm by benchmarks/tune_top_sphere_narrow.py (below)."""
    import re

    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_top_sphere_from")
    chosen = "from 7.6 cm, straight down first (chosen)"
    today = PlacementRules()
    assert search.CANDIDATES[chosen] == {"top_sphere_from": 0.076, "top_sphere_tilts": today.top_sphere_tilts}
    total = r"(?:^Totals: |; )([^:;]+): DEV (\d+) held in (\d+) of 120, guards (\d+) in (\d+) of 130"
    totals = {m[1]: tuple(map(int, m.groups()[1:])) for m in re.finditer(total, search.OUT.read_text(), re.M)}
    assert set(totals) == set(search.CANDIDATES)
    dev = {name: t[1] for name, t in totals.items()}
    assert dev[chosen] == max(dev.values()) == dev["from 7.2 cm, straight down first"] == 120
    assert dev["straight down first, tops over 8.5 cm only"] == dev["off (before)"] == 33
    assert totals[chosen][3] >= totals["off (before)"][3] == 77


def test_the_narrow_top_sphere_search_chose_today_s_threshold_on_its_generated_cylinders():
    """PlacementRules.top_sphere_from (7 cm, stop 45) is the chosen candidate of
    benchmarks/tune_top_sphere_narrow.py: on its 24 cylinders of 7-7.6 cm it holds the most
    trials, and its guards (stop 45's 7.6-8.5 cm cylinders, the section-width shapes) no fewer
    than 7.6 cm's."""
    import re

    from vmgrasp.sweeps.placement import PlacementRules

    search = _load_script("tune_top_sphere_narrow")
    chosen = "from 7.0 cm (chosen)"
    assert search.CANDIDATES[chosen]["top_sphere_from"] == PlacementRules().top_sphere_from == 0.07
    assert search.NARROW_WIDTHS == (0.070, 0.076) and search.NARROW_SEED not in (12, 2027, 2028)
    total = r"(?:^Totals: |; )([^:;]+): NARROW (\d+) held in (\d+) of 120, guards (\d+) in (\d+) of 230"
    totals = {m[1]: tuple(map(int, m.groups()[1:])) for m in re.finditer(total, search.OUT.read_text(), re.M)}
    assert set(totals) == set(search.CANDIDATES)
    narrow = {name: t[1] for name, t in totals.items()}
    assert narrow[chosen] == max(narrow.values()) > narrow["from 7.6 cm (stop 45's first choice)"]
    assert totals[chosen][3] >= totals["from 7.6 cm (stop 45's first choice)"][3]
