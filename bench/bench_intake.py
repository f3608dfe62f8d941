"""Benchmark of issue 14, item 1: `manip intake`'s derivation of one mesh (engine.intake.intake:
read, repair, shells, parts, orientations), on pybullet_data's meshes and on a generated mesh of
about 54,000 faces (a box with a ring handle: just above the target's 50,000).

    .venv/bin/python bench/bench_intake.py [--runs N]

Target: under 2 s for meshes of up to 50,000 faces. Figures go to docs/performance.md.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pybullet_data
import trimesh

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench_cli import report  # noqa: E402
from engine.intake import intake, intake_params  # noqa: E402
from engine.kb import load_parameters  # noqa: E402


def _params() -> dict:
    return intake_params(load_parameters(ROOT / "kb" / "parameters.yaml"))


def _large_mesh(folder: Path) -> Path:
    """A box with a ring handle, finely tessellated: about 54,000 faces."""
    box = trimesh.creation.box([6, 4, 3]).subdivide_to_size(0.13)
    handle = trimesh.creation.torus(1.5, 0.4, major_sections=180, minor_sections=60)
    handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    handle.apply_translation([4.2, 0, 0])
    path = folder / "large.stl"
    trimesh.util.concatenate([box, handle]).export(path)
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    params = _params()
    data = Path(pybullet_data.getDataPath())
    with tempfile.TemporaryDirectory() as folder:
        meshes = [(data / "objects" / "mug.urdf", {}), (data / "lego" / "lego.urdf", {}), (data / "teddy_vhacd.urdf", {}),
                  (data / "duck_vhacd.urdf", {}), (_large_mesh(Path(folder)), {"units": "in"})]
        for path, options in meshes:
            times = []
            for _ in range(args.runs):
                start = time.perf_counter()
                result = intake(path, params, **options)
                times.append(time.perf_counter() - start)
            faces = sum(len(part.mesh.faces) for part in result.parts)
            report(f"intake of {path.name} ({len(result.parts)} parts, {faces} faces after repair)", times, 2.0)


if __name__ == "__main__":
    main()
