"""The command line's grammar: every command, every option, each with its help."""
from __future__ import annotations

import argparse
import math

from ..limits import MAX_SIDE, side_in_range

EPILOG = """exit codes: 0 ok, 2 bad input (project, library, shader, arguments), 3 OpenGL failure or a crash of the
GL driver, 4 diff: I/O or input error, 70 internal error (a bug in nauscat), 124 --timeout reached,
130 interrupted (Ctrl-C). diff also exits 1 (warnings only), 2 (failures), 3 (shapes differ).

environment: NAUSCAT_MAX_MEMORY (bytes a project may make nauscat allocate, default 2 GiB),
NAUSCAT_PROJECTS (the folder of the scattering scenes bench and stability measure; default the checkout's
projects/ or ./projects), NAUSCAT_CACHE (reference and budget cache, default ~/.cache/nauscat),
NAUSCAT_DEBUG=1 (a traceback on internal errors), LP_NUM_THREADS (llvmpipe's rasteriser threads)."""


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = text.lower().split("x")
        size = int(w), int(h)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a size: write WIDTHxHEIGHT, e.g. 512x512") from None
    if not side_in_range(*size):
        raise argparse.ArgumentTypeError(f"size {text} is out of range: each side must be in [1, {MAX_SIDE}]")
    return size


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"'{text}' is not a positive whole number")
    return n


def _orders(text: str) -> str:
    if text == "all":
        return text
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"'{text}' is not an order count: give a positive integer or 'all'")
    return str(value)


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"'{text}' is not a positive number of seconds")
    return value


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"'{text}' is not a finite number >= 0")
    return value


def _tolerance(text: str) -> str:
    key, _sep, value = text.rpartition("=")
    _finite(value)  # NaN or infinity would turn every failure into a pass
    return text


def _define(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    try:
        number = float(value)
    except ValueError:
        number = math.nan
    if not sep or not name.strip() or not math.isfinite(number):
        raise argparse.ArgumentTypeError(f"'{text}' is not NAME=NUMBER (a finite number)")
    return name.strip(), number


def _project(p: argparse.ArgumentParser, what: str = "the project") -> None:
    p.add_argument("project", help=f"{what}: PROJECT.xml, or PROJECT.xml#PIPELINE to name its pipeline")
    p.add_argument("--pipeline", help="the pipeline to run (default: the project's active one); the same as "
                                      "PROJECT.xml#PIPELINE")
    _loading(p)


def _loading(p: argparse.ArgumentParser, whose: str = "of the project") -> None:
    p.add_argument("-D", "--define", type=_define, action="append", default=[], metavar="NAME=VALUE",
                   help=f"override a <constant> {whose} (repeatable)")
    p.add_argument("--allow-outside", action="append", default=[], metavar="FOLDER",
                   help="let the project read files in FOLDER, outside its own folder (repeatable)")
    p.add_argument("--lenient", action="store_true",
                   help="report unknown tags, missing shader/model/texture files and harmless unsupported features "
                        "as warnings")
    p.add_argument("--strict", action="store_true",
                   help="require well-formed XML and numbers without trailing junk (files outside the project "
                        "are refused in every mode)")


def _scenes_folder(p: argparse.ArgumentParser) -> None:
    p.add_argument("--projects", metavar="FOLDER", help="the scattering scenes (default $NAUSCAT_PROJECTS, the "
                                                        "checkout's projects/, or ./projects)")


def _sizes(text: str) -> list[tuple[int, int]]:
    out = []
    for part in text.split(","):
        part = part.strip()
        out.append(_size(part) if "x" in part.lower() else _size(f"{part}x{part}"))
    return out


def _running(p: argparse.ArgumentParser) -> None:
    p.add_argument("--allow-scripts", action="store_true",
                   help="run the project's pre/test/post scripts (Python or Lua): they are code, so off by default")
    p.add_argument("--timeout", type=_seconds, metavar="SECONDS", help="end the run if it takes longer")


def _compat(p: argparse.ArgumentParser) -> None:
    p.add_argument("--glsl-compat", action="store_true",
                   help="rewrite what only NVIDIA's permissive GLSL compiler accepts, each a located warning: enable "
                        "GL_ARB_shading_language_420pack for C-style initialisers, make a uniform declared vec3 in "
                        "one stage and vec4 in another vec4, lower #version 460 when no 4.60 feature is used "
                        "(default: refuse such shaders)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="nauscat", description="Run Nau3D-style XML projects headless on moderngl, "
                                     "compare ports pass by pass, and measure them against physics.",
                                     epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    def command(name: str, text: str) -> argparse.ArgumentParser:
        return sub.add_parser(name, help=text, description=text, epilog=EPILOG,
                              formatter_class=argparse.RawDescriptionHelpFormatter)

    r = command("render", "render a project to a PNG (headless by default)")
    _project(r)
    _running(r)
    r.add_argument("-o", "--output", help="PNG file to write (required unless --window)")
    _compat(r)
    r.add_argument("--size", type=_size, help="output size WIDTHxHEIGHT (default: the project's; targets of a fixed "
                                              "SIZE keep theirs)")
    r.add_argument("--frames", type=_positive, default=1, help="frames to render before reading (default 1)")
    r.add_argument("--window", action="store_true",
                   help="open a glfw window; drag to orbit the camera (with -o: close after --frames frames)")
    r.add_argument("--target", help="write this render-target attachment instead of the output (an RGBA target "
                                    "keeps its alpha)")
    r.add_argument("--alpha", action="store_true",
                   help="keep the output's alpha in the PNG (default: opaque RGB, what a window shows)")
    r.add_argument("--frame-time", type=_seconds, metavar="SECONDS",
                   help="advance TIMER and animations by SECONDS a frame instead of the wall clock (repeatable runs)")
    r.add_argument("--save-folder", metavar="FOLDER",
                   help="where scripts' saveTexture/saveBuffer write (default: the project's folder)")
    r.add_argument("--error-budget", type=_finite, nargs="?", const=1.0, metavar="STEPS",
                   help="render the cheapest configuration (a method of the project's scene folder, its model "
                        "levels and declared tunables) whose error after tone mapping stays within STEPS 8-bit steps "
                        "of the physical reference (default 1), and say why; measured once, cached (the first "
                        "time several minutes on two cores; with --budget-sweep quick at 32x32 a few)")
    r.add_argument("--budget-sweep", choices=["quick", "full"], default="full",
                   help="how many configurations --error-budget measures (default full)")

    v = command("validate", "load and check a project without OpenGL")
    _project(v)
    v.add_argument("--timeout", type=_seconds, metavar="SECONDS", help="end the run if it takes longer")
    v.add_argument("--nau3d", action="store_true",
                   help="also list, located, every construct Nau3D itself does not read (nauscat's extensions) "
                        "or fails on, and what `export --nau3d` writes instead")

    e = command("export", "write a project in another engine's form")
    _project(e)
    e.add_argument("--nau3d", action="store_true", required=True,
                   help="a plain Nau3D project that Nau3D's own GLUT demo opens (the only form so far)")
    e.add_argument("-o", "--output", required=True, help="the folder to write (created; files in it are replaced)")
    e.add_argument("--size", type=_size, help="the output size WIDTHxHEIGHT, also of size=\"output\" targets "
                                              "(default: the project's)")

    p = command("plan", "print which passes run, what each reads and writes, and what is skipped and why")
    _project(p)
    p.add_argument("--timeout", type=_seconds, metavar="SECONDS", help="end the run if it takes longer")

    c = command("capture", "render and save every pass's outputs (.npy + PNG + manifest.json)")
    _project(c)
    _running(c)
    c.add_argument("-o", "--output", required=True, help="the capture folder to write (replaced when complete)")
    _compat(c)
    c.add_argument("--size", type=_size, help="output size WIDTHxHEIGHT (default: the project's)")
    c.add_argument("--frames", type=_positive, default=1, help="frames to render; the last one is captured")

    d = command("diff", "compare two ports pass by pass (projects, PROJECT.xml#PIPELINE, captures or .npy images)")
    d.add_argument("a", help="the reference: PROJECT.xml, PROJECT.xml#PIPELINE, a capture folder or a .npy image")
    d.add_argument("b", help="the port to check, in the same forms")
    d.add_argument("--pipeline", help="the pipeline of both projects (unless given with #PIPELINE)")
    _loading(d)
    _running(d)
    d.add_argument("-o", "--output", help="report folder (report.html, report.json, junit.xml)")
    d.add_argument("--map", help="JSON mapping of pass (and output) names when the ports name them differently")
    d.add_argument("--tolerance", type=_tolerance, action="append", default=[], metavar="[PASS[.OUTPUT]=]VALUE",
                   help="failure threshold per channel (8-bit outputs in [0, 1]); repeat for per-pass values")
    d.add_argument("--warn", type=_finite, help="warning threshold (default: the failure threshold)")
    d.add_argument("--fail-percent", type=_finite, default=0.0, help="share of pixels allowed over the threshold, %%")
    d.add_argument("--size", type=_size, help="render both at this size (default: A's)")
    d.add_argument("--frames", type=_positive, default=1, help="frames to render; the last one is compared")
    d.add_argument("--no-flip", action="store_true", help="skip FLIP on the displayable outputs")
    d.add_argument("--own-cameras", action="store_true", help="do not give B the camera values of A")

    ref = command("reference", "the physical reference image of a project's view (numpy, no GL): every "
                               "scattering order, ozone and the ground, with error bars (typically 5-20 s at "
                               "64x48 on two cores the first time for an atmosphere, whose multiple-scattering "
                               "fields are then cached; --orders 1 in about a second)")
    _project(ref, "the project whose camera, sun and atmosphere to use")
    ref.add_argument("--timeout", type=_seconds, metavar="SECONDS", help="end the run if it takes longer")
    ref.add_argument("-o", "--output", required=True,
                     help="OUT.npy: (H, W, 3) float64 linear radiance; OUT.uncertainty.npy (1 sigma, same shape), "
                          "OUT.kind.npy ((H, W) uint8: 0 space, 1 ground, 2 sky), OUT.display.npy (tone-mapped, 8 bits) and "
                          "OUT.json (what was computed) "
                          "are written beside it; `nauscat diff OUT.npy PORT.xml` compares the port's sky, ground "
                          "and tonemap passes with them")
    ref.add_argument("--size", type=_size, help="image size (default: the project's)")
    ref.add_argument("--orders", type=_orders, default="all", metavar="N|all",
                     help="scattering orders: 1 (single scattering and the directly lit ground), N (orders 1..N) "
                          "or all (converged; the default)")
    ref.add_argument("--sun-disc", nargs="?", type=float, const=0.00935 / 2, default=0.0, metavar="RADIANS",
                     help="a sun disc of that angular radius instead of a point (alone: Bruneton's demo, "
                          "0.00935/2 rad); rays traced 7 times")
    ref.add_argument("--no-ozone", action="store_true", help="leave the atmosphere's ozone out")
    ref.add_argument("--no-ground", action="store_true", help="a black ground (no light reflected by it)")
    ref.add_argument("--ground-texture", metavar="IMAGE",
                     help="the ground's albedo texture (e.g. projects/common/earth.png) instead of the "
                          "project's uniform groundAlbedo")
    ref.add_argument("--samples", type=_positive, default=128, help="samples along each view ray")
    ref.add_argument("--sun-samples", type=_positive, default=64, help="samples along each ray towards the sun")
    ref.add_argument("--workers", type=_positive, help="processes for the tiles (default: one per core)")
    ref.add_argument("--dask", metavar="SCHEDULER_ADDRESS", help="run the tiles on a Dask cluster")
    ref.add_argument("--png", help="also write a tone-mapped PNG (the project's fExposure)")

    b = command("bench", "speed against accuracy: sweep methods, samples, tessellation, sizes (--quick: "
                         "about 50 s on two idle cores with nothing cached, 90 s of CPU time; the full sweep "
                         "10-20 min)")
    b.add_argument("--scene", default="all", metavar="SCENE",
                   help="which scene folder's sky-filling view to measure: a folder of --projects whose methods "
                        "declare a RENDERER sBenchView (default all of them)")
    _scenes_folder(b)
    b.add_argument("--size", type=_size, action="append", dest="sizes", metavar="WxH",
                   help="an image size instead of the sweep's (repeatable)")
    b.add_argument("--sizes", type=_sizes, dest="sizes", metavar="N,N,...",
                   help="square image sizes, e.g. 128,512,1024: the charts and front.md show each")
    b.add_argument("--quick", action="store_true",
                   help="a small sweep: each method as written and each axis at its cheap end (its sweep's first "
                        "value), 64x64, 5 frames, the precomputation timed in the first frame")
    b.add_argument("-o", "--output", required=True, help="folder for results.csv/json, front.md and the charts "
                                                         "(replaced when complete)")
    b.add_argument("--workers", type=_positive, help="processes (default: one per core; llvmpipe threads split)")
    b.add_argument("--dask", metavar="SCHEDULER_ADDRESS", help="run the configurations on a Dask cluster")
    b.add_argument("--frames", type=_positive, help="timed frames per configuration")
    _loading(b, "of every method that defines it")
    _running(b)

    st = command("stability", "sweep where the methods fail: maps of error and NaN/Inf (--quick: about 40 s of "
                              "CPU time, about 24 s on two idle cores; the full sweep 3-5 min)")
    st.add_argument("--quick", action="store_true", help="fewer points (145), 24x24")
    _scenes_folder(st)
    st.add_argument("-o", "--output", required=True, help="folder for stability.json and the maps (replaced when "
                                                          "complete)")
    st.add_argument("--workers", type=_positive, help="processes (default: one per core)")
    _loading(st, "of every port that defines it (the sweep's own values win)")
    _running(st)

    command("info", "print the OpenGL renderer, version and EGL devices")
    parser.set_defaults(commands=sub.choices)
    return parser


def parse(parser: argparse.ArgumentParser, argv):
    """The arguments; an option the command does not know is reported with that command's usage."""
    args, extra = parser.parse_known_args(argv)
    if extra:
        where = args.commands.get(args.command) if args.command else None
        (where or parser).error(f"unrecognized arguments: {' '.join(extra)}")
    del args.commands
    return args
