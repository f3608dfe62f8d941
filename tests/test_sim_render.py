"""Pictures of a simulated run (sim_check/render.py): one PNG before the strategy, one per
executed step and one at the end, drawn by PyBullet's CPU renderer."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.image import imread

from engine.strategies import plan, resolve_scene
from sim_check.render import CAPTION_HEIGHT, Camera, Snapshots, frame, render, save_png, scene_points, step_name, view_direction
from sim_check.simulate import simulate

pytestmark = pytest.mark.xdist_group("sim_render")   # one worker computes its rendered run once (make test: --dist loadgroup)

SCENE = ("half_cylinder", "flat", "table", "bin")
GRASP = "grasp(bimanual_power_grab,lateral(front),2)"  # the rank-1 strategy `simcheck --all` delivers: all 8 steps run
SIZE = (640, 480)


def _terms(reasoner):
    result = plan(reasoner, resolve_scene(reasoner, *SCENE))
    strategy = next(s for s in result.strategies if str(s.value(3).value) == GRASP)
    return result.scene, strategy.values()


@pytest.fixture(scope="module")
def run(kb, reasoner, tmp_path_factory):
    """One rendered run (``simulate(..., snapshots=)``); what the scene's first picture shows
    is read from the segmentation mask after step 1 (an approach: nothing has moved yet)."""
    scene, terms = _terms(reasoner)
    snapshots = Snapshots(tmp_path_factory.mktemp("render"), SIZE)
    seen = {}

    def look(world, result):
        if result.step == 1:
            _, mask = render(world, frame(scene_points(world), view_direction(world), SIZE[0] / SIZE[1]), SIZE)
            seen.update(drawn=set(np.unique(mask).tolist()), object=set(world.obj.all_bodies()), support=set(world.support_bodies))

    outcome = simulate(kb, scene, terms, on_step=look, snapshots=snapshots)
    return {"scene": scene, "terms": terms, "snapshots": snapshots, "outcome": outcome, "seen": seen}


def _image(path) -> np.ndarray:
    """The picture's RGB without its caption strip (floats 0-1)."""
    return imread(path)[:SIZE[1], :, :3]


def _orange(image: np.ndarray) -> int:
    """Pixels of the object's colour (orange, shaded): red well above blue, green in between."""
    red, green, blue = image[..., 0], image[..., 1], image[..., 2]
    return int(((red > 0.35) & (red - blue > 0.3) & (green > 0.25 * red) & (green < 0.75 * red)).sum())


def _blue(image: np.ndarray) -> int:
    """Pixels of the receiver's colour."""
    return int(((image[..., 2] > 0.3) & (image[..., 2] - image[..., 0] > 0.25)).sum())


def test_a_run_writes_a_picture_before_after_each_step_and_at_the_end(run):
    outcome, snapshots = run["outcome"], run["snapshots"]
    assert len(outcome.steps) == 8, outcome.steps  # the pictures of all 8 steps are checked
    expected = ["start-scene.png"] + [f"{step_name(step)}.png" for step in outcome.steps] + ["final.png"]
    assert [path.name for path in snapshots.paths] == expected
    assert expected[1:4] == ["step-1-approach.png", "step-2-extend.png", "step-3-grasp.png"]
    assert all(path.is_file() for path in snapshots.paths)
    assert sorted(p.name for p in snapshots.directory.iterdir()) == sorted(expected)
    assert len(snapshots.timings) == len(expected) and all(t > 0 for t in snapshots.timings)


def test_the_pictures_are_pngs_that_show_the_scene(run):
    snapshots = run["snapshots"]
    for path in snapshots.paths:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", path.name
        picture = imread(path)
        assert picture.shape[1] == SIZE[0] and picture.shape[0] >= SIZE[1] + CAPTION_HEIGHT, (path.name, picture.shape)
        image = _image(path)
        assert image.std() > 0.05, (path.name, image.std())          # not blank
        assert _blue(image) > 1000, (path.name, _blue(image))        # the bin is in view
    start = _image(snapshots.paths[0])
    assert _orange(start) > 30, _orange(start)                       # so is the object
    # the caption strip has text in it
    assert imread(snapshots.paths[0])[SIZE[1]:, :, :3].std() > 0.02


def test_the_pictures_follow_the_run(run):
    """Driving to the bin changes the picture; so does the release (the object drops into it)."""
    paths = {path.name: path for path in run["snapshots"].paths}
    grasp, at_bin = _image(paths["step-3-grasp.png"]), _image(paths["step-5-approach.png"])
    assert np.abs(grasp - at_bin).mean() > 0.005
    assert not np.array_equal(_image(paths["step-6-extend.png"]), _image(paths["step-7-release.png"]))


def test_rendering_does_not_change_the_outcome(kb, run):
    plain = simulate(kb, run["scene"], run["terms"])
    assert (plain.final, plain.position) == (run["outcome"].final, run["outcome"].position)


def test_final_without_the_world_reuses_the_last_picture(kb, run, tmp_path):
    """simulate() closes its world: final(outcome) alone captions the last step's image."""
    snapshots = Snapshots(tmp_path / "made" / "here", (160, 120), shadows=False)
    outcome = simulate(kb, run["scene"], run["terms"][:3], on_step=snapshots)
    snapshots.final(outcome)
    names = [path.name for path in snapshots.paths]
    assert names[-1] == "final.png" and names[-2] == f"{step_name(outcome.steps[-1])}.png", names
    last, final = imread(snapshots.paths[-2]), imread(snapshots.paths[-1])
    assert final.shape[1:] == last.shape[1:] == (160, 4) and min(final.shape[0], last.shape[0]) >= 120 + CAPTION_HEIGHT
    assert np.array_equal(final[:120], last[:120]) and not np.array_equal(final[120:], last[120:])
    with pytest.raises(ValueError):
        Snapshots(tmp_path / "empty").final(outcome)


def test_the_object_and_the_support_are_drawn(run):
    """Every body of the object shows in the start picture's segmentation mask, and the support
    (its top at least: the legs under it may be hidden)."""
    seen = run["seen"]
    assert seen["object"] <= seen["drawn"], sorted(seen["object"] - seen["drawn"])
    assert seen["support"] & seen["drawn"], (seen["support"], seen["drawn"])


def test_step_names_are_the_functor_of_the_value():
    class Step:
        step, value = 3, "grasp(bimanual_power_grab,lateral(front),2)"

    assert step_name(Step) == "step-3-grasp"


def test_the_camera_frames_every_point():
    rng = np.random.default_rng(1)
    points = rng.uniform([0, 0, 0], [180, 144, 60], (40, 3))
    aspect = 4 / 3
    camera = frame(points, [0.4, 0.5, 0.8], aspect)
    assert isinstance(camera, Camera)
    view, projection = (np.array(m).reshape(4, 4).T for m in camera.matrices(640, 480))
    clip = (projection @ view @ np.c_[np.array(points) * 0.0254, np.ones(len(points))].T).T
    ndc = clip[:, :3] / clip[:, 3:]
    assert np.all(np.abs(ndc[:, :2]) <= 0.9 + 1e-6), np.abs(ndc[:, :2]).max(axis=0)
    assert np.abs(ndc[:, :2]).max() > 0.85          # and no farther than needed
    assert np.all(np.abs(ndc[:, 2]) < 1)            # within the clipping planes


def _magenta(image: np.ndarray) -> int:
    """Pixels of the contact markers' colour (CONTACT_COLOUR, #d01c8b)."""
    red, green, blue = image[..., 0], image[..., 1], image[..., 2]
    return int(((red > 0.7) & (green < 0.25) & (blue > 0.4) & (blue < 0.7)).sum())


def test_a_picture_has_a_legend_its_whole_caption_and_the_hands_contacts(kb, reasoner, tmp_path):
    """While the hands touch the object its contacts are marked, in the scene and in a close-up
    of the hands; a legend names every colour; a long caption wraps instead of being cut."""
    result = plan(reasoner, resolve_scene(reasoner, "cylinder", "upright", "floor", "bin"))
    snapshots = Snapshots(tmp_path / "run", SIZE)
    simulate(kb, result.scene, result.strategies[0].values()[:4], on_step=snapshots)
    paths = {path.name: path for path in snapshots.paths}
    retract, approach = _image(paths["step-4-retract.png"]), _image(paths["step-1-approach.png"])
    assert _magenta(retract) > 20 and _magenta(approach) == 0, (_magenta(retract), _magenta(approach))
    inset = retract[int(SIZE[1] * 0.55):, int(SIZE[0] * 0.55):]   # the close-up sits in the lower right corner
    assert _magenta(inset) > 10 and np.abs(inset - approach[int(SIZE[1] * 0.55):, int(SIZE[0] * 0.55):]).mean() > 0.05
    legend = approach[:100, :160]                                 # a light box (the floor is grey) with swatches and text
    assert (legend.min(axis=2) > 0.9).mean() > 0.3 and legend.std() > 0.1
    long = "x " * 400
    path = tmp_path / "long.png"
    save_png(path, np.zeros((120, 160, 3), np.uint8), [(long, "black")])
    assert imread(path).shape[0] > 120 + CAPTION_HEIGHT * 4       # every word of it, on many lines
