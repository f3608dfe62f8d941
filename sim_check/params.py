"""The physical parameters of the simulation: ``kb/sim/physics.yaml``, validated."""

from __future__ import annotations

from pathlib import Path

from engine.descriptors import read_yaml
from engine.schema import Field, Validator

_MATERIAL = Field("mapping", schema={
    "density": Field("number", required=True), "friction": Field("number", required=True),
    "rolling_friction": Field("number", required=True), "restitution": Field("number", required=True)})

#: The numbers of each receiver capability (sim_check/receivers.py).
CAPABILITIES = {
    "cavity": Field("mapping", schema={"wall": Field("positive")}),
    "arms": Field("mapping", schema={"height": Field("positive"), "length": Field("positive"), "tip_diameter": Field("positive")}),
    "rods": Field("mapping", schema={"height": Field("positive"), "length": Field("positive"), "tip_diameter": Field("positive")}),
    "hands": Field("mapping", schema={
        "palm": Field("size"), "height": Field("positive"), "gap": Field("positive"), "reach": Field("positive"),
        "max_reach": Field("positive"), "support": Field("positive"), "squeeze": Field("positive"),
        "pinch_inset": Field("nonnegative"), "palm_mass": Field("positive")}),
    "grasping": Field("mapping", schema={"reach": Field("positive"), "height": Field("positive"),
                                         "bears": Field("positive")}),
}

PHYSICS = {
    "kind": Field("enum", required=True, choices=("physics",)),
    "simulation": Field("mapping", required=True, schema={
        "timestep": Field("positive", required=True), "solver_iterations": Field("int", required=True),
        "residual_threshold": Field("positive", required=True),
        "settle_time": Field("positive", required=True), "unstable_speed": Field("positive", required=True),
        "rest_speed": Field("positive", required=True), "max_settle_time": Field("positive", required=True),
        "steadied_damping": Field("positive", required=True), "steadied_speed": Field("positive", required=True),
        "least_body_mass": Field("nonnegative", required=True)}),
    "meshes": Field("mapping", required=True, schema={
        "cylinder_sections": Field("int", required=True, bounds=(3, 1024)),
        "sphere_subdivisions": Field("int", required=True, bounds=(0, 7)),
        "torus_sections": Field("list", required=True, item=Field("int", bounds=(3, 512)), count=2)}),
    "materials": Field("dict", required=True, item=_MATERIAL),
    "hands": Field("mapping", required=True, schema={
        "palm": Field("vector", required=True), "finger_length": Field("positive", required=True),
        "drive_force": Field("positive", required=True),
        "press_force": Field("positive", required=True),
        "speed": Field("positive", required=True), "reach": Field("positive", required=True),
        "push_distance": Field("positive", required=True), "push_tilt": Field("positive", required=True),
        "support_clearance": Field("positive", required=True), "press_shift": Field("nonnegative", required=True),
        "grip_depth": Field("positive", required=True), "landing_depth": Field("nonnegative", required=True),
        "landing_inset": Field("nonnegative", required=True),
        "rise": Field("positive", required=True),
        # open, flat palms (sim_check/flat_palms.py)
        "scoop_tilt": Field("nonnegative", required=True), "scoop_gap": Field("nonnegative", required=True),
        "scoop_force": Field("positive", required=True), "scoop_ease": Field("nonnegative", required=True),
        "toss": Field("mapping", required=True, schema={"rise": Field("positive", required=True),
                                                        "speed": Field("positive", required=True),
                                                        "acceleration": Field("positive", required=True)}),
        # the contact-only hand (sim_check/hand.py)
        "opening": Field("positive", required=True), "finger_height": Field("positive", required=True), "finger_force": Field("positive", required=True),
        "finger_speed": Field("positive", required=True), "acceleration": Field("positive", required=True),
        "palm_mass": Field("positive", required=True), "finger_mass": Field("positive", required=True),
        "friction": Field("positive", required=True), "spinning_friction": Field("nonnegative", required=True), "gear_erp": Field("positive", required=True),
        "contact_stiffness": Field("positive", required=True), "contact_damping": Field("positive", required=True),
        "confined": Field("enum", required=True, choices=("whole_hand",))}),
    "rope": Field("mapping", required=True, schema={"link_length": Field("positive", required=True),
                                                   "damping": Field("positive", required=True)}),
    "receiver_capabilities": Field("mapping", required=True, schema=CAPABILITIES),
    "receivers": Field("dict", required=True, item=Field("mapping", schema={
        "body": Field("dict", item=Field("mapping", schema={"box": Field("size"), "cylinder": Field("size", length=2)})),
        **CAPABILITIES})),
    "scene": Field("mapping", required=True, schema={"edge_inset": Field("number", required=True)}),
    "hanging_support": Field("mapping", required=True, schema={"release_force": Field("positive", required=True),
                                                                "pull_time": Field("positive", required=True)}),
    "robot": Field("mapping", required=True, schema={
        "base_radius": Field("positive", required=True), "base_height": Field("positive", required=True),
        "shoulder_height": Field("positive", required=True), "shoulder_width": Field("positive", required=True),
        "approach_distance": Field("positive", required=True), "delivery_distance": Field("positive", required=True),
        "lift": Field("positive", required=True), "retract_follow": Field("positive", required=True),
        "back_away": Field("nonnegative", required=True), "hold_still": Field("nonnegative", required=True)}),
    "agreement": Field("mapping", required=True, schema={"unjudged": Field("list", required=True, item=Field("mapping", schema={
        "label": Field("text", required=True), "why": Field("text", required=True), "detail": Field("text"),
        "support_type": Field("enum", choices=("surface", "hanging"))}))}),
    "noise": Field("mapping", required=True, schema={
        "object_position": Field("number", required=True), "hand_position": Field("number", required=True)}),
    "training": Field("mapping", required=True, schema={    # manip train --sim (sim_check/exploration.py)
        "trials": Field("int", required=True), "hold": Field("positive", required=True),
        "slip_distance": Field("positive", required=True), "slip_angle": Field("positive", required=True),
        "workers": Field("int", required=True)}),
    "tap": Field("mapping", required=True, schema={    # Figure 4-7's tap (sim_check/tap.py)
        "height_fraction": Field("positive", required=True), "speed": Field("positive", required=True),
        "stroke": Field("positive", required=True), "approach": Field("positive", required=True),
        "finger_radius": Field("positive", required=True), "finger_mass": Field("positive", required=True),
        "finger_force": Field("positive", required=True), "observe_time": Field("positive", required=True),
        "rest_speed": Field("positive", required=True), "topple_tilt": Field("positive", required=True),
        "roll_distance": Field("positive", required=True), "roll_turn": Field("positive", required=True),
        "fall_drop": Field("positive", required=True)}),
}

REQUIRED_MATERIALS = ("support", "hand")


def load_physics(kb_root: Path) -> dict:
    """``kb/sim/physics.yaml`` checked: one message naming the file, entry and field if not."""
    path = Path(kb_root) / "sim" / "physics.yaml"
    data = read_yaml(path)
    validator = Validator(path, "physics")
    validator.check_mapping(data, PHYSICS)
    for name in REQUIRED_MATERIALS:
        if name not in data["materials"]:
            raise validator.fail("materials", f"needs a material {name!r}")
    for name, receiver in data["receivers"].items():
        for part, shape in ((receiver or {}).get("body") or {}).items():
            if len(shape or {}) != 1:
                raise validator.fail(f"receivers.{name}.body.{part}", "must be one shape: box: [depth, width, height] "
                                                                     "or cylinder: [radius, height]")
    for section, fields in CAPABILITIES.items():
        missing = [key for key in fields.schema if key not in (data["receiver_capabilities"].get(section) or {})]
        if missing:
            raise validator.fail(f"receiver_capabilities.{section}", f"needs {', '.join(missing)}")
    if not 0 < data["hands"]["opening"] < data["hands"]["palm"][0]:
        raise validator.fail("hands.opening", "must be less than the palm's width (the fingers lie within it)")
    if data["tap"]["height_fraction"] > 1:
        raise validator.fail("tap.height_fraction", "must be a fraction of the object's height (at most 1)")
    if data["robot"]["retract_follow"] > 1:
        raise validator.fail("robot.retract_follow", "must be a share of a lift (at most 1)")
    return data


CALIBRATION = {
    "kind": Field("enum", required=True, choices=("calibration",)),
    "balls": Field("list", required=True, non_empty=True, item=Field("mapping", schema={
        "area": Field("positive", required=True), "hands": Field("enum", required=True, choices=(1, 2))})),
    "reach": Field("mapping", required=True, schema={
        "objects": Field("dict", required=True, item=Field("positive")),
        "fraction": Field("positive", required=True), "tolerance": Field("positive", required=True)}),
    "figure_4_20": Field("mapping", required=True, schema={
        name: Field("enum", required=True, choices=(0, 1, 2)) for name in ("one_hand", "few_contacts", "more_contact")}),
}


def load_calibration(kb_root: Path) -> dict:
    """``kb/sim/calibration.yaml`` checked: the thesis's calibration experiments and findings."""
    path = Path(kb_root) / "sim" / "calibration.yaml"
    data = read_yaml(path)
    validator = Validator(path, "calibration")
    validator.check_mapping(data, CALIBRATION)
    for name in ("fraction", "tolerance"):
        if data["reach"][name] > 1:
            raise validator.fail(f"reach.{name}", f"is a share of D (0 to 1), got {data['reach'][name]}")
    return data


#: The thesis's figures (chapter 6), as shares and as [count, total].
THESIS_FIGURES = ("overall_success", "pick_up_success", "delivery_success", "sensor_failures", "strategy_failures")

EVALUATION = {
    "kind": Field("enum", required=True, choices=("evaluation",)),
    "protocol": Field("mapping", required=True, schema={
        "max_attempts": Field("int", required=True), "scenes_per_experiment": Field("int", required=True)}),
    "thesis": Field("mapping", required=True, schema={
        "trials": Field("int", required=True), "experiments": Field("int", required=True),
        **{name: Field("nonnegative", required=True) for name in THESIS_FIGURES},
        "counts": Field("mapping", required=True, schema={
            name: Field("list", required=True, item=Field("int", bounds=(0, 100000)), count=2) for name in THESIS_FIGURES})}),
}


def load_evaluation(kb_root: Path) -> dict:
    """``kb/sim/evaluation.yaml`` checked: the evaluation protocol's settings and the thesis's figures."""
    path = Path(kb_root) / "sim" / "evaluation.yaml"
    data = read_yaml(path)
    validator = Validator(path, "evaluation")
    validator.check_mapping(data, EVALUATION)
    if data["protocol"]["max_attempts"] < 1:
        raise validator.fail("protocol.max_attempts", "must be at least 1")
    for name in THESIS_FIGURES:
        share, counts = data["thesis"][name], data["thesis"]["counts"][name]
        if share > 1:
            raise validator.fail(f"thesis.{name}", f"is a share (0 to 1), got {share}")
        if not 0 <= counts[0] <= counts[1] or counts[1] == 0:
            raise validator.fail(f"thesis.counts.{name}", f"must be [count, total], 0 <= count <= total, total > 0; got {counts}")
        if round(100 * counts[0] / counts[1]) != round(100 * share):
            raise validator.fail(f"thesis.counts.{name}", f"{counts[0]}/{counts[1]} does not round to the printed {share:.0%}")
    return data
