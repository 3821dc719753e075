"""The commands of the command line: each takes the parsed arguments and returns an exit code."""
from __future__ import annotations

import math
import os
import sys
import time

from ..errors import NauscatError
from .messages import EXIT_OK, print_diagnostics, say

_print_diagnostics = print_diagnostics


def options_of(args):
    """The one options value of a command line: -D, --lenient, --strict, --allow-outside, --allow-scripts
    and the studies' lints (commands without some of these options get the defaults)."""
    from ..project.options import LoadOptions
    from ..studies import lints

    return LoadOptions.of(getattr(args, "define", ()), getattr(args, "lenient", False), getattr(args, "strict", False),
                          getattr(args, "allow_outside", ()), getattr(args, "allow_scripts", False), lints.ALL)


def target_of(args, source: str | None = None):
    """PROJECT.xml#PIPELINE (the command's project, or `source`) with --pipeline."""
    from ..project.options import Target

    return Target.parse(args.project if source is None else source, getattr(args, "pipeline", None))


def output_parent(path: str) -> str:
    """The one rule for -o: the folders it names are made as needed (render, capture, diff, reference,
    bench and stability alike)."""
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise NauscatError(f"cannot make the folder {folder} for {path}: {exc.strerror}") from None
    return path


def _scripts_note(project) -> str | None:
    """What `validate` and `plan` always say about a project's scripts."""
    from ..project.model import project_scripts

    scripts = project_scripts(project)
    if not scripts:
        return None
    names = ", ".join(dict.fromkeys(f"{os.path.basename(s.path)}:{s.function} ({s.kind})" for s in scripts))
    return (f"this project runs scripts: {names}; render, capture and diff run them only with --allow-scripts")


def cmd_validate(args, options) -> int:
    from ..project.plan import make_plan

    project = target_of(args).load(options)
    graph = [d for pl in project.pipelines for d in make_plan(project, pl.name).diagnostics]
    _print_diagnostics([*project.diagnostics, *graph])
    _check_models(project)
    note = _scripts_note(project)
    if note:
        say(note)
    if getattr(args, "nau3d", False):
        from .nau3d import nau3d_listing

        nau3d_listing(project)
    passes = sum(len(p.passes) for p in project.pipelines)
    names = ", ".join(p.name + (" (active)" if p.name == project.active_pipeline else "") for p in project.pipelines)
    say(f"{args.project}: ok — project '{project.name}', {len(project.pipelines)} pipeline(s) ({names}), {passes} pass(es), "
          f"{len(project.libraries) - 1} material librar{'y' if len(project.libraries) == 2 else 'ies'}, "
          f"{len(project.warnings) + len(graph)} warning(s)")
    return EXIT_OK


def _check_models(project) -> None:
    """Read every model file the scenes name, as `render` would (Assimp's in its confined child): a
    model that cannot be read, or crashes Assimp, is a located error here too, not an `ok`."""
    from ..errors import LoadError
    from ..geometry.models import load_model
    from ..limits import memory_limit

    errors = []
    limit = memory_limit()
    for scene in project.scenes.values():
        for f in scene.files:
            def read(path, what, loc=f.loc):
                return project.access.read(path, f"{what} file", loc, limit=limit)
            try:
                load_model(f.path, read, swap_yz="SWAP_YZ" in scene.params, quotable=project.access.quotable)
            except LoadError as exc:
                errors += exc.errors
    if errors:
        raise NauscatError(errors)


def cmd_plan(args, options) -> int:
    from ..project.plan import make_plan

    target = target_of(args)
    project = target.load(options)
    _print_diagnostics(project.diagnostics)
    plan = make_plan(project, target.pipeline)
    _print_diagnostics(plan.diagnostics)
    note = _scripts_note(project)
    if note:
        say(note)
    say(plan.format())
    return EXIT_OK


def attachment_named(project, name: str) -> str:
    """The qualified render-target attachment --target names (short or qualified)."""
    try:
        found = project.find_attachment(name)
    except KeyError as exc:
        raise NauscatError(str(exc.args[0])) from None
    if found is None:
        raise NauscatError(f"--target '{name}' is not a render-target attachment; attachments: "
                           f"{', '.join(project.attachments()) or '(none)'}")
    return found


def cmd_render(args, options) -> int:
    from ..files import write_png
    from ..images import to_display
    from ..progress import Progress
    from ..render.execution.runtime import Runtime

    if not args.output and not args.window:
        raise NauscatError("render needs -o OUT.png (or --window to look at it)")
    if args.output and not args.output.lower().endswith(".png"):
        raise NauscatError(f"output '{args.output}' must be a .png file")
    t0 = time.perf_counter()
    target = target_of(args)
    if args.error_budget is not None:
        from ..studies import budget

        choice = budget.choose(target, options, size=args.size, steps=args.error_budget,
                               quick=args.budget_sweep == "quick")
        say(f"error budget: chose {choice.reason}", err=True)
        project, target = choice.project, target.with_pipeline(choice.pipeline)
    else:
        project = target.load(options)
    keep = (attachment_named(project, args.target),) if args.target else ()
    runtime = Runtime(project, size=args.size, backend="window" if args.window else "egl",
                      pipeline=target.pipeline, keep=keep, allow_scripts=options.allow_scripts,
                      glsl_compat=getattr(args, "glsl_compat", False))
    runtime.frame_time = args.frame_time
    if args.save_folder:
        if not os.path.isdir(args.save_folder):
            runtime.release()
            raise NauscatError(f"--save-folder {args.save_folder} is not a folder")
        runtime.save_folder = args.save_folder
    try:
        if args.window:
            # with -o: show --frames frames, then save what the window shows; without: until closed
            runtime.run_window(args.frames if args.output else None)
        else:
            with Progress(args.frames, "render", delay=2.0, show=args.frames > 1) as bar:  # when it takes a while
                for _ in range(args.frames):
                    runtime.render(1)
                    bar.step()
        if args.output:
            image = runtime.read(keep[0] if keep else "output")
            if args.size and keep and image.shape[1::-1] != tuple(args.size):
                runtime.warn_once(f"--size {args.size[0]}x{args.size[1]} does not apply to '{args.target}': its "
                                  f"render target has a fixed SIZE of {image.shape[1]}x{image.shape[0]}", None)
            # the default framebuffer as a window shows it (opaque RGB) unless --alpha; a target named
            # with --target is written as it is, alpha included
            write_png(output_parent(args.output), to_display(image, depth=bool(keep) and keep[0].endswith("Depth"),
                                              keep_alpha=bool(keep) or args.alpha))
        _print_diagnostics([*project.diagnostics, *runtime.diagnostics])
        renderer = runtime.ctx.info["GL_RENDERER"]
        if args.output:
            h, w = image.shape[:2]
            say(f"wrote {args.output} ({w}x{h}, {args.frames} frame(s), {len(runtime.plan.live)} pass(es)) in "
                f"{time.perf_counter() - t0:.2f} s on {renderer}")
    finally:
        runtime.release()
    return EXIT_OK


def cmd_bench(args, options) -> int:
    from ..studies import bench

    plan = bench.QUICK if args.quick else bench.FULL
    scenes = None if args.scene == "all" else (args.scene,)
    configs, skipped = bench.plan(scenes, quick=args.quick, sizes=args.sizes, projects=args.projects,
                                  options=options)
    meta = bench.machine()
    meta.update(quick=args.quick, configurations=len(configs), workers=args.workers, dask=args.dask,
                not_methods=bench.skipped_note(skipped))
    t0 = time.perf_counter()
    results = bench.run_sweep(configs, args.frames or plan["frames"], plan["warmup"], workers=args.workers,
                              dask_address=args.dask, quick=args.quick, options=options)
    meta["seconds"] = time.perf_counter() - t0
    paths = bench.write_results(results, args.output, meta)
    say(bench.front_table(results))
    say(f"{len(results)} configurations in {meta['seconds']:.0f} s on {meta.get('gl_renderer')}; "
          f"wrote {', '.join(os.path.basename(p) for p in paths.values())} to {args.output}")
    return EXIT_OK


def cmd_stability(args, options) -> int:
    from ..studies import stability

    t0 = time.perf_counter()
    results = stability.run(quick=args.quick, workers=args.workers, projects=args.projects, options=options)
    out = stability.write(results, args.output)
    say(f"{'port':<16}{'points':>7}{'NaN/Inf':>9}{'worst rel. RMSE':>17}{'in the fit':>12}{'switch jump':>13}")
    for port, s in out["summary"].items():
        say(f"{port:<16}{s['points']:>7}{s['nan_inf_points']:>9}{s['worst_rel_rmse']:>17.3g}"
              f"{s['in_fit_worst']:>12.3g}{s['switch_jump_8bit']:>13}")
    say("ground shaders, blue transmittance as written / consistent:")
    for row in out["ground"]:
        flag = "  > 1!" if row["exceeds_one"] else ""
        say(f"  radius {row['radius']:<8g} {row['shader']:<22} {row['T_written_blue']:.3f} / "
              f"{row['T_consistent_blue']:.3f}{flag}")
    say(f"{len(results)} points in {time.perf_counter() - t0:.0f} s; wrote {out['json']} and "
          f"{len(out['maps'])} maps")
    return EXIT_OK


def cmd_info(args, options) -> int:
    from ..render.gl.context import create_standalone, egl_devices

    ctx = create_standalone()
    info = ctx.info
    say(f"renderer:  {info['GL_RENDERER']}")
    say(f"vendor:    {info['GL_VENDOR']}")
    say(f"version:   {info['GL_VERSION']}")
    say(f"GLSL:      {ctx.version_code}")
    say(f"max texture size: {info.get('GL_MAX_TEXTURE_SIZE')}")
    ctx.release()
    for line in egl_devices():
        say(f"EGL {line}")
    threads = os.environ.get("LP_NUM_THREADS")
    say(f"LP_NUM_THREADS: {threads if threads else '(unset: llvmpipe uses one thread per core)'}")
    return EXIT_OK


def cmd_capture(args, options) -> int:
    from ..captures import save
    from ..render.execution.capture import capture

    target = target_of(args)
    project = target.load(options)
    cap = capture(project, size=args.size, frames=args.frames, pipeline=target.pipeline,
                  allow_scripts=options.allow_scripts, glsl_compat=getattr(args, "glsl_compat", False))
    manifest = save(cap, args.output)
    ran = [p for p in cap.passes if p.status == "ran"]
    for p in cap.passes:
        outs = ", ".join(f"{n} {a.shape[1]}x{a.shape[0]}x{a.shape[2]} {a.dtype}" for n, a in p.outputs.items())
        timing = f"{1000 * p.seconds:.2f} ms" if p.seconds is not None else p.status
        say(f"  {p.name:<16} {timing:>10}  {outs or p.reason}")
    say(f"captured {len(ran)} pass(es) of '{cap.info['pipeline']}' into {args.output} ({manifest}) on "
        f"{cap.info['gl_renderer']}")
    return EXIT_OK


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise NauscatError(f"{what}: '{text}' is not a finite number >= 0 (NaN or infinity would turn every "
                           "failure into a pass)")
    return value


def _tolerances(args):
    from ..comparison import Tolerance

    default, per_pass = None, {}
    for item in args.tolerance:
        key, sep, value = item.rpartition("=")
        number = _number(value, f"--tolerance '{item}'")
        if sep:
            per_pass[key] = number
        else:
            default = number
    fail = default if default is not None else 1e-6
    base = Tolerance(fail=fail, warn=args.warn if args.warn is not None else fail, fail_percent=args.fail_percent)
    return base, {k: Tolerance(fail=v, warn=min(v, base.warn) if args.warn is not None else v,
                               fail_percent=args.fail_percent) for k, v in per_pass.items()}


def _diff_source(source: str, args, options):
    """A diff side: a project (loaded here, with the command line's options) and its pipeline, or a
    capture folder or .npy image as it is."""
    target = target_of(args, source)
    if not target.is_project:
        return source
    return target.load(options), target.pipeline


def cmd_diff(args, options) -> int:
    from ..comparison import compare, report

    tolerance, per_pass = _tolerances(args)
    sides = [_diff_source(source, args, options) for source in (args.a, args.b)]
    result = compare(*sides, size=args.size, frames=args.frames, mapping=args.map, tolerance=tolerance,
                     per_pass=per_pass, flip=not args.no_flip, same_camera=not args.own_cameras,
                     allow_scripts=options.allow_scripts)
    say(result.table())
    from ..comparison.metrics import flip_available

    if not args.no_flip and not flip_available():
        say("note: FLIP was not measured: it needs the optional extra, pip install 'nauscat[flip]' (or pass "
            "--no-flip)", err=True)
    if args.output:
        paths = report.write(result, args.output)
        say(f"report: {paths['html']} (also report.json, junit.xml)")
    words = {0: "all outputs within tolerance", 1: "warnings only", 2: "failures", 3: "shapes differ"}
    say(f"exit {result.exit_code}: {words[result.exit_code]}")
    return result.exit_code


def cmd_reference(args, options) -> int:
    """The physical reference of a project's view: every order (or --orders N), ozone and the ground
    unless left out; OUT.npy (radiance) with OUT.uncertainty.npy, OUT.kind.npy, OUT.display.npy and OUT.json beside
    it (the layout `diff` reads: passes sky, ground and tonemap), written all or nothing."""
    import json

    import numpy as np

    from ..files import atomic_write, write_png
    from ..images import to_display
    from ..progress import Progress
    from ..studies import reference as R

    if not args.output.endswith(".npy"):
        raise NauscatError(f"output '{args.output}' must be a .npy file (OUT.npy; OUT.uncertainty.npy, "
                           "OUT.kind.npy and OUT.json are written beside it)")
    target = target_of(args)
    project = target.load(options)
    orders = None if args.orders == "all" else int(args.orders)
    t0 = time.perf_counter()
    with Progress(None, "reference", delay=1.0) as bar:  # one bar from the start: the fields, then the tiles
        ref = R.reference_image(project, target.pipeline, args.size, args.samples, args.sun_samples, orders=orders,
                                ozone=not args.no_ozone, ground=not args.no_ground, texture=args.ground_texture,
                                workers=args.workers, dask_address=args.dask, progress=bar.track,
                                sun_radius=args.sun_disc)
    seconds = time.perf_counter() - t0
    exposure = R.exposure_of(project)
    files = R.layout_paths(args.output)
    sidecar = R.layout_sidecar(project, target.pipeline, ref, exposure, args.output,
                               ozone=not args.no_ozone, ground=not args.no_ground, seconds=seconds)
    arrays = {"radiance": ref.radiance, "uncertainty": ref.uncertainty, "kind": ref.kind.astype(np.uint8),
              "display": R.display_of(ref.radiance, exposure)}
    output_parent(args.output)
    written = []
    try:
        for key, arr in arrays.items():
            atomic_write(files[key], lambda fh, arr=arr: np.save(fh, arr))
            written.append(files[key])
        atomic_write(files["sidecar"], lambda fh: fh.write(json.dumps(sidecar, indent=1).encode()))
        written.append(files["sidecar"])
        if args.png:
            write_png(output_parent(args.png), to_display((1.0 - np.exp(-exposure * ref.radiance)).astype(np.float32)))
    except BaseException:
        for path in written:  # nothing half-written: the layout is whole or absent
            try:
                os.unlink(path)
            except OSError:
                pass
        raise
    h, w = ref.radiance.shape[:2]
    kinds = {name: int((ref.kind == k).sum()) for k, name in R.KINDS.items()}
    worst = R.worst_uncertainty(ref)
    say(f"wrote {args.output} ({w}x{h}x3 float64 radiance, {sidecar['model']}; pixels {kinds}; uncertainty "
        f"at most {100 * worst:.2g} % of the radiance{'' if ref.converged else ', NOT converged'}) and "
        f"{', '.join(os.path.basename(files[k]) for k in ('uncertainty', 'kind', 'display', 'sidecar'))} in {seconds:.1f} s"
        f"{' (cached)' if ref.from_cache else ''}")
    return EXIT_OK


COMMANDS = {"stability": cmd_stability, "bench": cmd_bench, "reference": cmd_reference, "render": cmd_render, "validate": cmd_validate, "plan": cmd_plan, "info": cmd_info,
            "capture": cmd_capture, "diff": cmd_diff}


def cmd_export(args, options) -> int:
    from .nau3d import export

    if os.path.exists(args.output) and not os.path.isdir(args.output):
        raise NauscatError(f"-o {args.output} exists and is not a folder")
    target = target_of(args)
    return export(target.load(options), args, target.pipeline)


COMMANDS["export"] = cmd_export
