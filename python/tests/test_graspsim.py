"""The graspsim Python module against the graspsim program and against itself."""

import json
import os
import signal
import threading

import numpy as np
import pytest

import graspsim
from conftest import SCENES, run_cli

GRASPS = 40  # samples per plan of the cylinder: enough for usable and rejected grasps


@pytest.fixture(scope="module")
def cylinder(cylinder_path):
    return graspsim.load_scene(str(cylinder_path))


@pytest.fixture(scope="module")
def planned(cylinder):
    return graspsim.plan(cylinder, grasps=GRASPS, seed=3, threads=1)


@pytest.fixture(scope="module")
def cli_plan(cylinder_path, tmp_path_factory):
    """The CLI's grasps.json for the same scene and seed, on two threads."""
    out = tmp_path_factory.mktemp("cli_plan")
    run_cli("plan", cylinder_path, "-o", out, "--grasps", GRASPS, "--seed", 3, "--threads", 2,
            "--quiet", "--no-png")
    doc = json.loads((out / "grasps.json").read_text())
    assert doc["format"] == "graspsim grasps 2"
    return {**doc, "grasps": named_fields(doc)}


def named_fields(doc):
    """The grasps of a grasps.json as dicts of named fields, as version 1 wrote them (README)."""
    if doc.get("format") != "graspsim grasps 2":
        return doc["grasps"]
    per_unit = round(1 / doc["record_unit"])  # the integers count units of 1e-7 (m, rad)
    links = doc["links"]

    def hand(g):
        g["contacts"] = [{"link": links[row[0]], "position": [k / per_unit for k in row[1:4]],
                          "normal": [k / per_unit for k in row[4:7]]} for row in g["contacts"]]
        pose = [k / per_unit for k in g["hand_pose"]]
        g["hand_pose"] = {"position": pose[:3], "quaternion_wxyz": pose[3:]}
        g["joint_angles_rad"] = [k / per_unit for k in g["joint_angles_rad"]]
        if g.get("natural") is not None:
            g["natural"] = dict(zip(doc["natural_columns"], g["natural"]))
        return g

    grasps = []
    for row in doc["grasps"]:
        g = hand({**doc["grasp_defaults"], **row})
        for key in ("rejection", "volume", "natural", "task", "shake"):
            g.setdefault(key, None)
        if "hands" in g:
            g["hands"] = [hand(h) for h in g["hands"]]
        grasps.append(g)
    return grasps


def by_id(result):
    return {g.id: g for g in result.grasps}


# ---- plan against the CLI ------------------------------------------------------------------------

def test_plan_gives_the_grasps_of_the_cli_grasps_json(planned, cli_plan):
    records = cli_plan["grasps"]
    # both keep every usable grasp and a few rejected examples per reason (compact results)
    assert cli_plan["summary"]["samples"] == GRASPS
    assert len(records) == len(planned.grasps)
    assert [g.id for g in planned.grasps] == [r["id"] for r in records]  # same ranking
    for g, r in zip(planned.grasps, records):
        assert g.sample_seed == r["sample_seed"]
        assert g.rejection == (r["rejection"] or "")
        assert g.force_closure == r["force_closure"]
        assert g.epsilon == pytest.approx(r["epsilon"], rel=1e-12, abs=1e-15)
        assert g.roll == pytest.approx(r["roll_rad"], abs=1e-15)
        np.testing.assert_allclose(g.position, r["hand_pose"]["position"], atol=1e-15)
        np.testing.assert_allclose(g.quaternion, r["hand_pose"]["quaternion_wxyz"], atol=1e-12)
        np.testing.assert_allclose(g.joints, r["joint_angles_rad"], atol=1e-15)
        assert [c.link for c in g.contacts] == [c["link"] for c in r["contacts"]]
        for c, rc in zip(g.contacts, r["contacts"]):
            np.testing.assert_allclose(c.position, rc["position"], atol=1e-15)
            np.testing.assert_allclose(c.normal, rc["normal"], atol=1e-15)
    s = cli_plan["summary"]
    assert (planned.summary.samples, planned.summary.usable, planned.summary.force_closure) == (
        s["samples"], s["usable"], s["force_closure"])
    assert planned.summary.rejections == s["rejections"]
    assert planned.summary.usable > 0, "the comparison must include usable grasps"
    assert planned.summary.usable < GRASPS, "the comparison must include rejected grasps"
    assert any(r["rejection"] for r in records), "the comparison must include rejected examples"


def test_write_gives_the_cli_file_apart_from_the_thread_count(planned, cli_plan, tmp_path):
    written = planned.write(str(tmp_path), pictures=False)
    assert written[0] == str(tmp_path / "grasps.json")
    doc = json.loads((tmp_path / "grasps.json").read_text())
    for key in ("summary", "approach", "part_pose", "links", "grasp_defaults"):
        assert doc[key] == cli_plan[key], key
    assert named_fields(doc) == cli_plan["grasps"]
    assert not list(tmp_path.glob("*.png"))


# ---- numpy views -------------------------------------------------------------------------------

def test_arrays_have_one_row_per_grasp_in_rank_order(planned):
    n = len(planned.grasps)
    dof = len(planned.dof_names)
    assert dof > 0
    assert planned.poses.shape == (n, 7) and planned.poses.dtype == np.float64
    assert planned.joints.shape == (n, dof) and planned.joints.dtype == np.float64
    for name in ("epsilon", "volume", "roll"):
        a = getattr(planned, name)
        assert a.shape == (n,) and a.dtype == np.float64, name
    assert planned.ids.dtype == np.int64
    assert planned.usable.dtype == np.bool_ and planned.force_closure.dtype == np.bool_
    np.testing.assert_array_equal(planned.ids, [g.id for g in planned.grasps])
    np.testing.assert_array_equal(planned.epsilon, [g.epsilon for g in planned.grasps])
    np.testing.assert_array_equal(planned.poses[5], planned.grasps[5].pose)
    np.testing.assert_array_equal(planned.joints[5], planned.grasps[5].joints)
    np.testing.assert_allclose(np.linalg.norm(planned.poses[:, 3:], axis=1), 1, atol=1e-12)
    # the volume is not computed by default: NaN in the array, None on the grasp
    assert np.isnan(planned.volume).all() and planned.grasps[0].volume is None


def test_contact_table_lists_every_contact_with_its_grasp_row(planned):
    table = planned.contacts
    k = sum(len(g.contacts) for g in planned.grasps)
    assert k > 0
    assert table["grasp"].shape == (k,) and table["grasp"].dtype == np.int64
    assert table["id"].shape == (k,)
    assert table["position"].shape == (k, 3) and table["normal"].shape == (k, 3)
    assert len(table["link"]) == k
    row = 0
    for i, g in enumerate(planned.grasps):
        for c in g.contacts:
            assert table["grasp"][row] == i and table["id"][row] == g.id
            np.testing.assert_array_equal(table["position"][row], c.position)
            assert table["link"][row] == c.link
            row += 1
    np.testing.assert_allclose(np.linalg.norm(table["normal"], axis=1), 1, atol=1e-9)


# ---- quality -----------------------------------------------------------------------------------

def test_quality_matches_the_cli_quality_command(cli_plan, tmp_path):
    record = next(r for r in cli_plan["grasps"] if r["force_closure"])
    path = tmp_path / "grasp.json"
    path.write_text(json.dumps(record))
    expected = json.loads(run_cli("quality", path).stdout)
    got = graspsim.quality(record["contacts"], mu=record["mu"], edges=record["edges"],
                           torque_origin=record["torque_origin"],
                           torque_scale=record["torque_scale"])
    assert got["force_closure"] == expected["force_closure"] is True
    assert got["epsilon"] == pytest.approx(expected["epsilon"], rel=1e-12)
    assert got["volume"] == pytest.approx(expected["volume"], rel=1e-12)
    # the same contacts as a K x 6 array and as Contact objects
    array = np.array([c["position"] + c["normal"] for c in record["contacts"]])
    as_array = graspsim.quality(array, record["mu"], record["edges"], record["torque_origin"],
                                record["torque_scale"])
    assert as_array["epsilon"] == got["epsilon"]
    objects = [graspsim.Contact(c["position"], c["normal"], c["link"]) for c in record["contacts"]]
    assert graspsim.quality(objects, record["mu"], record["edges"], record["torque_origin"],
                            record["torque_scale"])["epsilon"] == got["epsilon"]


def test_quality_of_a_grasp_equals_its_planned_epsilon(planned):
    g = next(g for g in planned.grasps if g.force_closure)
    q = graspsim.quality(g.contacts, g.mu, g.edges, g.torque_origin, g.torque_scale)
    assert q["epsilon"] == pytest.approx(g.epsilon, rel=1e-12)
    assert q["volume"] > 0


# ---- errors ------------------------------------------------------------------------------------

def test_a_bad_scene_raises_value_error_with_the_cli_message(tmp_path):
    text = (SCENES / "cylinder.yaml").read_text().replace("grasps: 200", "grasps: 200\n  grasp: 3")
    bad = tmp_path / "cylinder.yaml"
    bad.write_text(text.replace("meshes/", str(SCENES / "meshes") + "/"))
    cli = run_cli("plan", bad, "-o", tmp_path / "out", check=False)
    assert cli.returncode == 2
    with pytest.raises(ValueError) as error:
        graspsim.load_scene(str(bad))
    message = str(error.value)
    assert cli.stderr.strip() == "graspsim: error: " + message
    assert message.startswith(f"{bad}:") and "grasp" in message


def test_a_missing_file_raises_value_error_naming_it():
    with pytest.raises(ValueError, match="no_such_scene.yaml"):
        graspsim.load_scene("no_such_scene.yaml")


def test_a_scene_dict_error_names_the_key():
    with pytest.raises(ValueError) as error:
        graspsim.Scene({"part": {"mesh": str(SCENES / "meshes" / "cylinder.stl")}, "colour": 1})
    assert str(error.value).startswith("<dict>:") and "colour" in str(error.value)


def test_bad_plan_and_quality_parameters_raise_value_error(cylinder):
    with pytest.raises(ValueError, match=r"grasps must be > 0 \(was 0\)"):
        graspsim.plan(cylinder, grasps=0)
    with pytest.raises(ValueError, match="edges"):
        graspsim.quality(np.zeros((4, 6)), edges=2)
    with pytest.raises(ValueError, match="K x 6"):
        graspsim.quality(np.zeros((4, 5)))
    with pytest.raises(ValueError, match="view"):
        graspsim.render(cylinder, view="sideways", size=(32, 32))


# ---- scenes ------------------------------------------------------------------------------------

def test_scene_fields_read_as_the_file_says(cylinder):
    assert cylinder.name == "cylinder" and cylinder.units == "m"
    assert cylinder.part.mesh.endswith("meshes/cylinder.stl")
    assert cylinder.part.mass == pytest.approx(0.3)
    np.testing.assert_allclose(cylinder.part.pose[:3, 3], [0, 0, 0.001])
    assert [o.name for o in cylinder.obstacles] == ["table"]
    assert cylinder.grip == "Spherical Grip"
    np.testing.assert_allclose(cylinder.approach_point, [0.005, 0, 0.150])
    assert (cylinder.seed, cylinder.grasps, cylinder.time) == (1, 200, None)
    assert cylinder.hand["name"] == "human" and cylinder.hand["side"] == "right"


def test_a_scene_from_a_dict_plans_as_its_file(cylinder):
    meshes = SCENES / "meshes"
    scene = graspsim.Scene({
        "units": "m",
        "part": {"mesh": "cylinder.stl", "pose": {"position": [0, 0, 0.001]}, "mass_kg": 0.3},
        "obstacles": [{"name": "table", "mesh": "table.stl"}],
        "grip": "Spherical Grip",
        "approach": {"point": [0.005, 0, 0.150]},
    }, base_dir=str(meshes))
    a = graspsim.plan(scene, grasps=12, seed=5, threads=1)
    b = graspsim.plan(cylinder, grasps=12, seed=5, threads=1)
    assert [g.id for g in a.grasps] == [g.id for g in b.grasps]
    np.testing.assert_array_equal(a.epsilon, b.epsilon)
    np.testing.assert_array_equal(a.poses, b.poses)


# ---- threads, progress, interruption -------------------------------------------------------------

def test_the_grasps_do_not_depend_on_the_thread_count(cylinder, planned):
    two = graspsim.plan(cylinder, grasps=GRASPS, seed=3, threads=2)
    assert two.threads == 2 and planned.threads == 1
    np.testing.assert_array_equal(two.ids, planned.ids)
    np.testing.assert_array_equal(two.epsilon, planned.epsilon)
    np.testing.assert_array_equal(two.joints, planned.joints)


def test_two_python_threads_planning_at_once_get_their_own_results(cylinder):
    seeds = (11, 12)
    alone = {s: graspsim.plan(cylinder, grasps=20, seed=s, threads=1) for s in seeds}
    results, errors = {}, []
    start = threading.Barrier(len(seeds))

    def run(seed):
        try:
            start.wait()
            results[seed] = graspsim.plan(cylinder, grasps=20, seed=seed, threads=1)
        except Exception as e:  # reported below: an exception in a thread would be lost
            errors.append(e)

    threads = [threading.Thread(target=run, args=(s,)) for s in seeds]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for s in seeds:
        np.testing.assert_array_equal(results[s].ids, alone[s].ids)
        np.testing.assert_array_equal(results[s].epsilon, alone[s].epsilon)
        np.testing.assert_array_equal(results[s].poses, alone[s].poses)
    assert not np.array_equal(alone[11].epsilon, alone[12].epsilon), "the seeds must differ"


def test_progress_is_reported_a_few_times_a_second_and_at_the_end(cylinder):
    calls = []
    result = graspsim.plan(cylinder, grasps=GRASPS, seed=3, threads=1,
                           progress=lambda done, seconds: calls.append((done, seconds)))
    assert calls, "progress was never called"
    assert calls[-1] == (result.summary.samples, result.summary.seconds)
    done = [c[0] for c in calls]
    assert done == sorted(done)
    # the planner's clock: between two reports before the final one at least 0.25 s
    seconds = [c[1] for c in calls[:-1]]
    assert all(b - a >= 0.25 for a, b in zip(seconds, seconds[1:]))


def test_an_exception_in_progress_stops_the_plan_and_is_raised(cylinder):
    def progress(done, seconds):
        raise ZeroDivisionError("from progress")
    with pytest.raises(ZeroDivisionError, match="from progress"):
        graspsim.plan(cylinder, grasps=5000, seed=3, threads=1, progress=progress)


def test_ctrl_c_interrupts_a_plan_and_returns_the_samples_done(cylinder):
    started = threading.Event()

    def progress(done, seconds):
        if done > 0:
            started.set()

    def press_ctrl_c():
        started.wait()
        os.kill(os.getpid(), signal.SIGINT)

    presser = threading.Thread(target=press_ctrl_c)
    presser.start()
    result = graspsim.plan(cylinder, grasps=5000, seed=3, threads=2, progress=progress,
                           keep_rejected=True)
    presser.join()
    assert result.interrupted
    n = result.summary.samples
    assert 0 < n < 5000
    assert sorted(result.ids) == list(range(n))  # a prefix of the samples, as a time budget gives
    # and the same grasps an uninterrupted plan of that many samples gives
    full = graspsim.plan(cylinder, grasps=n, seed=3, threads=1, keep_rejected=True)
    assert not full.interrupted
    np.testing.assert_array_equal(result.ids, full.ids)
    np.testing.assert_array_equal(result.epsilon, full.epsilon)


# ---- colour, render, shake, hands ----------------------------------------------------------------

def test_color_gives_one_value_per_vertex(cylinder):
    c = graspsim.color(cylinder, "psd", threads=1)
    v = c["vertices"].shape[0]
    assert c["method"] == "psd" and v > 0
    assert c["vertices"].shape == (v, 3) and c["normals"].shape == (v, 3)
    assert c["values"].shape == (v,) and c["values"].dtype == np.float64
    assert c["triangles"].shape[1] == 3 and c["triangles"].max() < v
    finite = c["values"][np.isfinite(c["values"])]
    assert finite.size > 0 and (finite >= 0).all()
    # the cylinder stands 1 mm above the table: its bottom vertices are that close to it
    assert finite.min() == pytest.approx(0.001, abs=2e-4)


def test_render_returns_an_rgb_image_of_the_requested_size(cylinder, planned):
    image = graspsim.render(cylinder, size=(64, 48), supersample=1, threads=1)
    assert image.shape == (48, 64, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 2, "the picture is blank"
    grasp = graspsim.render(cylinder, planned.grasps[0], view="iso", size=(64, 48), supersample=1)
    assert grasp.shape == (48, 64, 3) and not np.array_equal(grasp, image)


def test_shake_fills_the_outcome_of_the_best_usable_grasp(cylinder, planned):
    shaken = graspsim.shake(cylinder, planned, top=1, threads=1)
    assert len(shaken) == 1
    assert shaken[0].id == planned.grasps[0].id and shaken[0].usable
    assert shaken[0].shake is not None and shaken[0].shake.slip_m >= 0
    assert planned.grasps[0].shake is None  # the plan's own grasps are left as they were


def test_hands_and_grips_list_the_built_in_human_hand():
    hands = {h["name"]: h for h in graspsim.hands()}
    assert "human" in hands
    grips = graspsim.grips("human")
    assert "Spherical Grip" in [g["name"] for g in grips]
    assert [g["name"] for g in grips] == hands["human"]["grips"]
    for g in grips:
        assert g["q_open"].shape == g["q_closed"].shape == (hands["human"]["dofs"],)
        assert len(g["dof_names"]) == hands["human"]["dofs"]
    with pytest.raises(ValueError, match="robot"):
        graspsim.grips("robot")


def test_help_of_plan_reads_its_parameters():
    doc = graspsim.plan.__doc__
    for word in ("grasps", "time", "threads", "seed", "progress", "Ctrl-C", "ValueError"):
        assert word in doc, word


def test_the_readme_shows_the_example_script():
    from conftest import SOURCE_DIR
    readme = (SOURCE_DIR / "README.md").read_text()
    script = (SOURCE_DIR / "docs" / "examples" / "cem_box_epsilon.py").read_text()
    block = readme.split("```python\n", 1)[1].split("```", 1)[0]
    assert script.endswith(block) and "graspsim.plan" in block


def test_group_and_scores_of_the_plan_are_those_of_the_cli(planned, cli_plan):
    # the choice fields (issue 12) where grasps.json records them
    records = cli_plan["grasps"]
    assert "group" in records[0]
    np.testing.assert_array_equal(planned.group, [r["group"] for r in records])
    assert [g.group for g in planned.grasps] == [r["group"] for r in records]
