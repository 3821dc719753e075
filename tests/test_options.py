"""One options value: the command line's -D, --allow-outside, --allow-scripts (LoadOptions) and
PROJECT.xml#PIPELINE (Target) reach the studies' loads and runtimes, in their worker processes too."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from nauscat.errors import NauscatError
from nauscat.project.options import LoadOptions, Target
from tests.conftest import QUAD_VS

# a method of a scene folder as small as it gets: its sky pass writes the constant SKY as radiance,
# its material library lives outside its folder, and its pipeline runs a Python pre script
PROJECT = """
<?xml version="1.0" ?>
<project name="tiny method" width="8" height="8">
  <assets>
    <constants>
      <constant name="SKY" value="0.1" sweep="0.1 0.3" />
    </constants>
    <attributes>
      <attribute type="RENDERER" name="skyValue" data="FLOAT" value="SKY" />
      <attribute type="RENDERER" name="fInnerRadius" data="FLOAT" value="1.0" />
      <attribute type="RENDERER" name="fOuterRadius" data="FLOAT" value="1.025" />
      <attribute type="RENDERER" name="fScaleDepth" data="FLOAT" value="0.25" />
      <attribute type="RENDERER" name="fKr" data="FLOAT" value="0.0025" />
      <attribute type="RENDERER" name="fKm" data="FLOAT" value="0.001" />
      <attribute type="RENDERER" name="fESun" data="FLOAT" value="15" />
      <attribute type="RENDERER" name="g" data="FLOAT" value="-0.99" />
      <attribute type="RENDERER" name="v3Wavelength" data="VEC3" x="0.65" y="0.57" z="0.475" />
      <attribute type="RENDERER" name="fExposure" data="FLOAT" value="1.0" />
      <attribute type="RENDERER" name="bSkyToneMapped" data="BOOL" value="false" />
      <attribute type="RENDERER" name="scatteringOrders" data="INT" value="1" />
    </attributes>
    <cameras><camera name="C"><POSITION x="0" y="0" z="2" /></camera></cameras>
    <lights><light name="Sun"><DIRECTION x="0" y="0" z="-1" /></light></lights>
    <materialLibs><materialLib filename="../lib/m.mlib"/></materialLibs>
  </assets>
  <pipelines>
    <pipeline name="view">
      <preScript file="s.py" script="setup" />
      <pass class="quad" name="sky">
        <camera name="C" />
        <lights><light name="Sun" /></lights>
        <renderTarget name="skyRT" fromLibrary="M" />
        <material name="sky" fromLibrary="M" />
      </pass>
    </pipeline>
  </pipelines>
</project>
"""
MLIB = """
<?xml version="1.0" ?>
<materialLib name="M">
  <renderTargets>
    <renderTarget name="skyRT"><SIZE width="8" height="8" /><colors><color name="sky" internalFormat="RGBA32F" /></colors></renderTarget>
  </renderTargets>
  <shaders><shader name="sky" vs="q.vert" ps="sky.frag" /></shaders>
  <materials>
    <material name="sky">
      <shader name="sky"><values><valueof uniform="value" type="RENDERER" context="CURRENT" component="skyValue" /></values></shader>
    </material>
  </materials>
</materialLib>
"""
SKY_FS = """
#version 330
uniform float value;
out vec4 color;
void main() { color = vec4(value, value, value, 1.0); }
"""


@pytest.fixture
def tiny(write_files, tmp_path):
    write_files({"scene/p.xml": PROJECT, "scene/s.py": "def setup():\n    pass\n", "lib/m.mlib": MLIB,
                 "lib/q.vert": QUAD_VS, "lib/sky.frag": SKY_FS})
    return tmp_path


def truth_of(tmp_path, value: float):
    from nauscat.studies import truths

    path = tmp_path / f"truth-{value}.npz"
    np.savez(path, radiance=np.full((8, 8, 3), value), kind=np.full((8, 8), 2, np.uint8),
             uncertainty=np.zeros((8, 8, 3)))
    return truths.Refs(str(path), str(path), None, 1.0, "own")


def test_target_and_options_are_frozen_values():
    t = Target.parse("a/p.xml#view")
    assert (t.path, t.pipeline) == ("a/p.xml", "view")
    assert Target.parse("a/p.xml", "view") == t and Target.parse("a/p.xml").pipeline is None
    with pytest.raises(NauscatError, match="names pipeline 'view' but --pipeline says 'other'"):
        Target.parse("a/p.xml#view", "other")
    options = LoadOptions.of({"SKY": 2}, allow_outside=["x"])
    assert options.defines == (("SKY", 2.0),) and options.allow_outside == ("x",)
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.strict = True
    assert options.with_defines({"B": 1}).defines == (("SKY", 2.0), ("B", 1.0))


def test_the_options_reach_the_bench_runtimes_in_their_workers(tiny):
    """-D SKY=0.3 makes the sky 0.3, measured against a truth of 0.3 in a worker process; without
    --allow-outside the method does not load (--strict), without --allow-scripts its runtime refuses to run."""
    from nauscat.studies import bench

    folder = str(tiny / "lib")
    options = LoadOptions.of({"SKY": 0.3}, strict=True, allow_outside=[folder], allow_scripts=True)
    project = options.load(str(tiny / "scene" / "p.xml"))
    configs = [bench.Config(project.path, "view", "p", (8, 8))]
    row = bench.run_sweep(configs, frames=1, warmup=0, workers=1, progress=False, refs=[truth_of(tiny, 0.3)],
                          options=options)[0]
    assert row["sky_truth_rel_rmse"] == pytest.approx(0.0, abs=1e-6)  # the define reached the GL runtime
    row = bench.run_sweep(configs, frames=1, warmup=0, workers=1, progress=False, refs=[truth_of(tiny, 0.3)],
                          options=dataclasses.replace(options, defines=()))[0]
    assert row["sky_truth_rel_rmse"] == pytest.approx(2 / 3, rel=1e-5)  # as written: 0.1 against 0.3
    with pytest.raises(NauscatError, match="outside"):
        LoadOptions(strict=True).load(project.path)
    with pytest.raises(NauscatError, match="allow-scripts"):
        bench.run_sweep(configs, frames=1, warmup=0, workers=1, progress=False, refs=[truth_of(tiny, 0.3)],
                        options=dataclasses.replace(options, allow_scripts=False))


def test_the_budget_loads_its_candidates_with_the_options(tiny):
    from nauscat.studies import budget

    options = LoadOptions.of({"SKY": 0.3}, strict=True, allow_outside=[str(tiny / "lib")])
    project = options.load(str(tiny / "scene" / "p.xml"))
    found, skipped = budget.candidates(project, "view", options)
    assert [meth.name for meth, _ in found] == ["p"] and not skipped
    assert found[0][1].constants["SKY"] == 0.3
    keys = {budget.cache_key(project, "view", (8, 8), True, o) for o in (options, LoadOptions())}
    assert len(keys) == 2  # another -D is another cache entry
