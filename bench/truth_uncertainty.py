"""The seed views' error bars: the full reference (ozone, the earth.png ground) of each of the six
seed views at SIZE² (2 workers), the largest and median relative uncertainty on its sky and ground
pixels (truth_check's statistics), and the wall times (fields cold, then cached). Writes
bench/results/truth/uncertainty-SIZE.json.

    python3 bench/truth_uncertainty.py [SIZE]
"""
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import truth_check as tcheck  # noqa: E402  (it puts the repository on the path)

import nauscat  # noqa: E402
from nauscat.studies.reference import atmosphere_of, load_texture, reference_image  # noqa: E402


def main():
    tex = load_texture(tcheck.EARTH_TEXTURE)
    size = int(sys.argv[1]) if len(sys.argv) > 1 else 64
    rows = []
    for scene, pipeline in tcheck.VIEWS:
        project = nauscat.load(str(tcheck.ROOT / "projects" / scene / "unity.xml"))
        base = atmosphere_of(project)
        full = base.replace(**base.earth_ozone_scaled()).replace(ground_texture=tex)
        t0 = time.perf_counter()
        img = reference_image(project, pipeline, (size, size), orders=None, atmosphere=full, workers=2)
        t = time.perf_counter() - t0
        st = tcheck._stats(img, tcheck._daylight_zenith(base))
        rows.append(dict(view=f"{scene}/{pipeline}", seconds=t, timings=img.timings, stats=st))
        print(scene, pipeline, f"{t:.1f} s", img.timings, json.dumps(st), flush=True)
    (tcheck.OUT / f"uncertainty-{size}.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
