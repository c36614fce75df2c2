"""The Python module against the command line, on a bundled capture and the simulated workcell.

Run by ctest (tests/CMakeLists.txt: python_module) with PYTHONPATH at the built module,
BEAMGRASP_BIN at the program and BEAMGRASP_SOURCE at the source tree.
"""
import json
import os
import subprocess

import numpy as np
import pytest

import beamgrasp

SOURCE = os.environ.get("BEAMGRASP_SOURCE", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("BEAMGRASP_BIN", os.path.join(SOURCE, "build", "app", "beamgrasp"))
CAPTURE = os.path.join(SOURCE, "datasets", "hexnut-tilted")


@pytest.fixture(scope="module")
def capture():
    return beamgrasp.load_capture(CAPTURE)


@pytest.fixture(scope="module")
def modelled(capture):
    return beamgrasp.model(capture)


def test_the_capture_as_read(capture):
    assert capture.views == 9
    assert capture.laser_frames > 10
    assert capture.image_size == (640, 480)
    assert capture.view_image(0).shape == (480, 640)
    assert capture.view_image(0).dtype == np.uint8
    assert capture.laser_image(0).shape == (480, 640, 3)
    assert capture.view_pose(0).shape == (4, 4)
    assert capture.camera["K"].shape == (3, 3)


def test_plan_gives_the_grasp_the_command_line_gives(tmp_path, modelled):
    out = tmp_path / "plan"
    subprocess.run([BIN, "plan", CAPTURE, "--out", str(out)], check=True, capture_output=True)
    cli = json.load(open(out / "grasp.json"))["grasp"]
    g = beamgrasp.plan(modelled)[0]
    assert np.abs(g.world_from_tool.reshape(16) - np.array(cli["world_from_tool"])).max() <= 1e-9
    assert abs(g.width - cli["width"]) <= 1e-9
    # The hull's inward excess under each pad, as grasp.json's contacts state it.
    assert list(g.inward_excess) == [c["inward_excess"] for c in cli["contacts"]]
    assert all(0 <= e <= 12 for e in g.inward_excess)
    # The arm of the part's weight about the closing line, as grasp.json's quality states it.
    assert g.gravity_lever_mm == cli["quality"]["gravity_lever_mm"]
    assert 0 <= g.gravity_lever_mm < 30
    names = [name for name, _ in g.waypoints]
    assert names == ["approach", "grasp", "lift"]
    for (_, pose), wp in zip(g.waypoints, json.load(open(out / "grasp.json"))["waypoints"]):
        assert np.abs(pose.reshape(16) - np.array(wp["world_from_tool"])).max() <= 1e-9


def test_a_gripper_as_a_dict_or_a_file(tmp_path, modelled):
    narrow = {"max_opening": 40.0, "jaw_width": 12.0}
    g = beamgrasp.plan(modelled, gripper=narrow, top=3)
    assert all(x.width < 40.0 for x in g)
    f = tmp_path / "gripper.json"
    f.write_text(json.dumps(narrow))
    h = beamgrasp.plan(modelled, gripper=str(f), top=3)
    assert [x.width for x in g] == [x.width for x in h]
    with pytest.raises(beamgrasp.InputError, match="max_opening"):
        beamgrasp.plan(modelled, gripper={"max_opening": -5})


def test_the_model_is_a_closed_mesh_in_numpy(modelled):
    v, f = modelled.vertices, modelled.faces
    assert v.ndim == 2 and v.shape[1] == 3 and v.dtype == np.float64
    assert f.ndim == 2 and f.shape[1] == 3 and f.min() >= 0 and f.max() < len(v)
    # Closed: every edge is shared by exactly two faces.
    edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert (counts == 2).all()
    assert set(modelled.timings_ms) == {"silhouettes", "carve", "laser", "combine", "mesh"}


def test_streaming_gives_the_model_of_the_whole_capture(capture, modelled):
    lo, hi = capture.workspace
    s = beamgrasp.ModelStream(capture.camera, lo, hi, views=capture.views, laser_frames=capture.laser_frames,
                              laser_plane=capture.laser_plane, laser_origin=capture.laser_origin,
                              outside_image=capture.outside_image)
    # Frames and views interleaved, as an arm delivers them when it sweeps between views.
    for i in reversed(range(capture.laser_frames)):
        s.add_laser_frame(i, capture.laser_image(i), capture.laser_pose(i))
    for i in range(capture.views):
        s.add_view(i, capture.view_image(i), capture.view_pose(i))
    streamed = s.finish()
    assert np.array_equal(streamed.vertices, modelled.vertices)
    assert np.array_equal(streamed.faces, modelled.faces)
    g, h = beamgrasp.plan(streamed)[0], beamgrasp.plan(modelled)[0]
    assert np.array_equal(g.world_from_tool, h.world_from_tool)
    with pytest.raises(beamgrasp.PipelineError, match="finished already"):
        s.finish()


def test_a_stream_without_laser_frames_runs_the_segmentation_rounds(tmp_path):
    # A rendered capture on a blue cloth with folds, its laser frames dropped: a photograph set.
    # Its views take the colour path, and the model from the folder runs a round of multi-view
    # segmentation; the stream, given the same views, must give the same model.
    cap = tmp_path / "cloth"
    subprocess.run([BIN, "capture", "--sim", "--object", "hexnut", "--pose", "tilted", "--seed", "3", "--pad", "blue",
                    "--pad-folds", "3", "--out", str(cap)], check=True, capture_output=True)
    j = json.load(open(cap / "capture.json"))
    j.pop("laser")
    json.dump(j, open(cap / "capture.json", "w"))
    photos = beamgrasp.load_capture(str(cap))
    assert photos.laser_frames == 0
    batch = beamgrasp.model(photos)
    assert batch.segmentation_rounds == 1
    lo, hi = photos.workspace
    s = beamgrasp.ModelStream(photos.camera, lo, hi, views=photos.views, outside_image=photos.outside_image)
    for i in range(photos.views):
        s.add_view(i, photos.view_image(i), photos.view_pose(i))
    streamed = s.finish()
    assert streamed.segmentation_rounds == 1
    assert np.array_equal(streamed.vertices, batch.vertices)
    assert np.array_equal(streamed.faces, batch.faces)


def test_a_stream_missing_a_view_says_which(capture):
    lo, hi = capture.workspace
    s = beamgrasp.ModelStream(capture.camera, lo, hi, views=capture.views)
    for i in range(capture.views - 1):
        s.add_view(i, capture.view_image(i), capture.view_pose(i))
    with pytest.raises(beamgrasp.PipelineError, match="8"):
        s.finish()


def test_errors_carry_the_command_lines_messages(capture):
    with pytest.raises(beamgrasp.InputError, match="/nonexistent/capture.json"):
        beamgrasp.load_capture("/nonexistent")
    with pytest.raises(beamgrasp.InputError, match="carve"):
        beamgrasp.model(capture, carve="voxels")
    with pytest.raises(beamgrasp.InputError, match="beam_size"):
        beamgrasp.model(capture, beam_size=0.01)
    lo, hi = capture.workspace
    s = beamgrasp.ModelStream(capture.camera, lo, hi, views=2)
    with pytest.raises(beamgrasp.InputError, match="uint8"):
        s.add_view(0, np.zeros((480, 640), np.float32), np.eye(4))
    with pytest.raises(beamgrasp.InputError, match="camera's size"):
        s.add_view(0, np.zeros((48, 64), np.uint8), np.eye(4))
    with pytest.raises(beamgrasp.InputError, match="index 5"):
        s.add_view(5, capture.view_image(0), np.eye(4))
    assert issubclass(beamgrasp.InputError, beamgrasp.Error)


def test_png_helpers_round_trip(tmp_path):
    img = (np.arange(48 * 64) % 251).astype(np.uint8).reshape(48, 64)
    png = beamgrasp.encode_png(img)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    beamgrasp.write_png(str(tmp_path / "a.png"), img)
    assert (tmp_path / "a.png").read_bytes()[:8] == png[:8]


def test_the_simulated_workcell_moves_grabs_and_refuses(capture):
    wc = beamgrasp.sim.Workcell(object="hexnut", pose="flat", seed=1, physics=False)
    frame = wc.grab()
    assert frame["image"].shape == (480, 640) and frame["image"].dtype == np.uint8
    wc.laser(True)
    assert wc.grab()["image"].shape == (480, 640, 3)
    wc.laser(False)
    here = wc.pose()
    assert here["robot_from_tool"].shape == (4, 4) and not here["moving"]
    far = here["robot_from_tool"].copy()
    far[0, 3] += 5000  # five metres away
    with pytest.raises(beamgrasp.MotionError):
        wc.move_to(robot_from_tool=far)
    near = here["robot_from_tool"].copy()
    near[2, 3] += 20
    seconds = wc.move_to(robot_from_tool=near, motion="straight", speed_mm_s=50)
    assert 0.3 < seconds < 2.0
    assert np.abs(wc.pose()["robot_from_tool"] - near).max() < 1e-6
    assert wc.gripper_close(10.0) == pytest.approx(10.0)  # nothing between the jaws
