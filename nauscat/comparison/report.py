"""Reports of a comparison: report.html (opens from disk, no server, no network), report.json and
JUnit XML for CI."""
from __future__ import annotations

import html
import json
import math
import os
import re
from xml.sax.saxutils import quoteattr

import numpy as np
from ..files import write_png, write_text
from .diff import FAIL, PASS, SHAPE, WARN, Comparison, OutputResult, common_channels, masked_outputs
from ..images import css_gradient, heat_map, to_display
from .metrics import error_image

STATUS_COLOURS = {"pass": "#2e7d32", "warn": "#b26a00", "fail": "#c62828", "shape": "#6a1b9a",
                  "only-a": "#b26a00", "only-b": "#b26a00", "idle": "#607d8b"}


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "_", text).strip("_") or "x"


def _fmt(value, digits=4) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "∞" if value > 0 else "−∞"
        return f"{value:.{digits}g}"
    return str(value)


def write(comparison: Comparison, folder: str) -> dict[str, str]:
    """Write report.html, report.json and junit.xml (and the pictures) into `folder`, all or nothing:
    the folder is filled under a temporary name and replaces `folder` only when complete."""
    from ..files import atomic_folder

    names = {"html": "report.html", "json": "report.json", "junit": "junit.xml"}
    with atomic_folder(folder) as tmp:
        os.makedirs(os.path.join(tmp, "images"), exist_ok=True)
        pictures = _pictures(comparison, tmp)
        texts = {"html": render_html(comparison, pictures), "json": json.dumps(as_json(comparison), indent=2),
                 "junit": junit_xml(comparison)}
        for key, name in names.items():
            write_text(os.path.join(tmp, name), texts[key])
    return {key: os.path.join(folder, name) for key, name in names.items()}


def _pictures(comparison: Comparison, folder: str) -> dict[tuple, dict]:
    out = {}
    for p in comparison.passes:
        pa = comparison.a.pass_named(p.name_a) if p.name_a else None
        pb = comparison.b.pass_named(p.name_b) if p.name_b else None
        for o in p.outputs:
            key = (p.name, o.name_a or o.name_b)
            slug = _slug(f"{p.name}-{o.name_a or o.name_b}")
            entry = {}
            depth = (o.name_a or o.name_b or "").endswith("Depth")
            if pa is not None and o.name_a in pa.outputs:
                entry["a"] = f"images/{slug}-a.png"
                write_png(os.path.join(folder, entry["a"]), to_display(pa.outputs[o.name_a], depth))
            if pb is not None and o.name_b in pb.outputs:
                entry["b"] = f"images/{slug}-b.png"
                write_png(os.path.join(folder, entry["b"]), to_display(pb.outputs[o.name_b], depth))
            if o.metrics is not None:
                arr_a, arr_b, _ = masked_outputs(pa, pb, o.name_a, o.name_b)  # what was compared
                err = error_image(*common_channels(arr_a, arr_b))
                finite = err[np.isfinite(err)]
                vmax = float(finite.max()) if finite.size and finite.max() > 0 else 1.0
                entry["heat"] = f"images/{slug}-diff.png"
                entry["vmax"] = vmax
                write_png(os.path.join(folder, entry["heat"]), heat_map(err, vmax))
            out[key] = entry
    return out


def _metrics_rows(o: OutputResult) -> str:
    mt = o.metrics
    if mt is None:
        return f"<p class='note'>{html.escape(o.note)}</p>"
    at = "–" if mt.max_at is None else f"row {mt.max_at[0]}, column {mt.max_at[1]}, channel {mt.max_at[2]}"
    rows = [("max |A−B|", f"{_fmt(mt.max_abs)} at {at}"), ("mean |A−B|", _fmt(mt.mean_abs)),
            ("RMSE", _fmt(mt.rmse)), ("relative MSE", _fmt(mt.rel_mse)),
            ("PSNR", f"{_fmt(mt.psnr, 5)} dB (data range {_fmt(mt.data_range)})"),
            ("pixels over tolerance", f"{100 * mt.over_fail:.3f} % (warn: {100 * mt.over_warn:.3f} %)"),
            ("NaN / Inf", f"A {mt.nan_a} / {mt.inf_a}, B {mt.nan_b} / {mt.inf_b}"),
            ("tolerance", o.tolerance.describe()), ("shape", f"{o.shape_a} {o.dtype_a} / {o.shape_b} {o.dtype_b}")]
    if mt.flip is not None:
        rows.append(("FLIP (mean, LDR)", _fmt(mt.flip)))
    body = "".join(f"<tr><th>{k}</th><td>{html.escape(v)}</td></tr>" for k, v in rows)
    note = f"<p class='note'>{html.escape(o.note)}</p>" if o.note else ""
    return f"<table class='metrics'>{body}</table>{note}"


def render_html(c: Comparison, pictures: dict) -> str:
    a, b = c.a.info, c.b.info

    def badge(status: str) -> str:
        return f"<span class='badge' style='background:{STATUS_COLOURS.get(status, '#444')}'>{status}</span>"

    summary = []
    for p in c.passes:
        outs = p.outputs or [None]
        for o in outs:
            mt = o.metrics if o else None
            first = " ⟵ first divergent" if p.name == c.first_divergent and (o is None or o is p.outputs[0]) else ""
            anchor = _slug(p.name)
            summary.append(
                f"<tr><td><a href='#{anchor}'>{html.escape(p.name)}</a>{first}</td>"
                f"<td>{html.escape((o.name_a or o.name_b) if o else '–')}</td>"
                f"<td>{badge(o.status if o else p.status)}</td>"
                f"<td>{_fmt(mt.max_abs) if mt else ''}</td><td>{_fmt(mt.mean_abs) if mt else ''}</td>"
                f"<td>{_fmt(mt.rmse) if mt else ''}</td><td>{_fmt(mt.psnr, 4) if mt else ''}</td>"
                f"<td>{f'{100 * mt.over_fail:.2f}' if mt else ''}</td>"
                f"<td>{_fmt(mt.flip) if mt and mt.flip is not None else ''}</td></tr>")
    sections = []
    for p in c.passes:
        first = "<span class='first'>first divergent pass</span>" if p.name == c.first_divergent else ""
        parts = [f"<section id='{_slug(p.name)}' class='pass {p.status}'>",
                 f"<h2>{html.escape(p.name)} {badge(p.status)} {first}</h2>"]
        if p.note:
            parts.append(f"<p class='note'>{html.escape(p.note)}</p>")
        for o in p.outputs:
            pics = pictures.get((p.name, o.name_a or o.name_b), {})
            label = o.name_a if o.name_a == o.name_b else f"{o.name_a or '–'} ~ {o.name_b or '–'}"
            figs = []
            for key, caption in (("a", c.label_a), ("b", c.label_b), ("heat", "|A − B|")):
                if key in pics:
                    figs.append(f"<figure><img src='{pics[key]}' alt='{html.escape(caption)}'>"
                                f"<figcaption>{html.escape(caption)}</figcaption></figure>")
            scale = ""
            if "vmax" in pics:
                scale = (f"<div class='scale'><span>0</span><div class='ramp'></div>"
                         f"<span>{_fmt(pics['vmax'])}</span><span class='unit'>max over channels of |A − B|; "
                         f"magenta: NaN or Inf</span></div>")
            parts.append(f"<div class='output'><h3>{html.escape(label)} {badge(o.status)}</h3>"
                         f"<div class='figs'>{''.join(figs)}</div>{scale}{_metrics_rows(o)}</div>")
        parts.append("</section>")
        sections.append("".join(parts))
    overall = {0: "pass", 1: "warn", 2: "fail", 3: "shape"}[c.exit_code]
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>nauscat diff: {html.escape(c.label_a)} vs {html.escape(c.label_b)}</title>
<style>
body {{ font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; background: #fafafa; }}
h1 {{ font-size: 1.4em; }} h2 {{ font-size: 1.15em; margin: 0 0 .5em; }} h3 {{ font-size: 1em; }}
table {{ border-collapse: collapse; }} td, th {{ padding: 2px 8px; border-bottom: 1px solid #ddd; text-align: left; }}
.badge {{ color: #fff; border-radius: 3px; padding: 0 6px; font-size: .85em; }}
.first {{ color: #c62828; font-weight: bold; margin-left: .5em; }}
section.pass {{ background: #fff; border: 1px solid #ddd; border-radius: 4px; padding: 1em; margin: 1em 0; }}
section.fail, section.shape {{ border-left: 6px solid #c62828; }}
.figs {{ display: flex; gap: 12px; flex-wrap: wrap; }}
figure {{ margin: 0; }} figure img {{ width: 256px; image-rendering: pixelated; border: 1px solid #ccc; background: #000; }}
figcaption {{ text-align: center; font-size: .85em; }}
.scale {{ display: flex; align-items: center; gap: 6px; margin: .4em 0; font-size: .85em; }}
.ramp {{ width: 256px; height: 12px; background: linear-gradient(to right, {css_gradient()}); border: 1px solid #999; }}
.unit, .note {{ color: #555; }} table.metrics th {{ font-weight: normal; color: #555; }}
</style></head>
<body data-status="{overall}">
<h1>nauscat diff — {badge(overall)} exit code {c.exit_code}</h1>
<table class="meta">
<tr><th></th><th>A</th><th>B</th></tr>
<tr><th>source</th><td>{html.escape(c.label_a)}</td><td>{html.escape(c.label_b)}</td></tr>
<tr><th>project</th><td>{html.escape(str(a.get('project_name', '')))}</td><td>{html.escape(str(b.get('project_name', '')))}</td></tr>
<tr><th>pipeline</th><td>{html.escape(str(a.get('pipeline', '')))}</td><td>{html.escape(str(b.get('pipeline', '')))}</td></tr>
<tr><th>size</th><td>{a.get('size')}</td><td>{b.get('size')}</td></tr>
<tr><th>renderer</th><td>{html.escape(str(a.get('gl_renderer', '')))}</td><td>{html.escape(str(b.get('gl_renderer', '')))}</td></tr>
</table>
<p>First divergent pass: <b>{html.escape(c.first_divergent or 'none')}</b> (a later pass inherits its error).</p>
<table class="summary"><tr><th>pass</th><th>output</th><th>status</th><th>max |A−B|</th><th>mean |A−B|</th>
<th>RMSE</th><th>PSNR dB</th><th>% over</th><th>FLIP</th></tr>
{''.join(summary)}</table>
{''.join(sections)}
<p id="image-status">images: not checked (scripts off)</p>
<script>
window.addEventListener("load", function () {{
  var imgs = Array.prototype.slice.call(document.images);
  var ok = imgs.filter(function (i) {{ return i.complete && i.naturalWidth > 0; }}).length;
  document.getElementById("image-status").textContent = "images loaded: " + ok + "/" + imgs.length;
  document.body.setAttribute("data-images", ok + "/" + imgs.length);
}});
</script>
</body></html>
"""


def as_json(c: Comparison) -> dict:
    return {
        "exit_code": c.exit_code, "first_divergent": c.first_divergent,
        "a": {"label": c.label_a, **c.a.info}, "b": {"label": c.label_b, **c.b.info},
        "passes": [{
            "name_a": p.name_a, "name_b": p.name_b, "status": p.status, "note": p.note,
            "outputs": [{"name_a": o.name_a, "name_b": o.name_b, "status": o.status, "note": o.note,
                         "shape_a": list(o.shape_a) if o.shape_a else None,
                         "shape_b": list(o.shape_b) if o.shape_b else None, "dtype_a": o.dtype_a,
                         "dtype_b": o.dtype_b, "tolerance": o.tolerance.__dict__,
                         "metrics": o.metrics.as_json() if o.metrics else None} for o in p.outputs],
        } for p in c.passes],
    }


def junit_xml(c: Comparison) -> str:
    cases = []
    failures = errors = 0
    for p in c.passes:
        outs = p.outputs or [None]
        for o in outs:
            name = f"{p.name}.{(o.name_a or o.name_b) if o else '(pass)'}"
            status = o.status if o else p.status
            detail = html.escape(o.note if o else p.note)
            if o and o.metrics:
                mt = o.metrics
                detail = html.escape(f"max_abs={_fmt(mt.max_abs)} mean_abs={_fmt(mt.mean_abs)} rmse={_fmt(mt.rmse)} "
                                     f"psnr={_fmt(mt.psnr)} over={100 * mt.over_fail:.3f}% {o.note}".strip())
            body = f"<system-out>{detail}</system-out>"
            if status == FAIL:
                failures += 1
                body = f"<failure message={quoteattr('difference over tolerance')}>{detail}</failure>"
            elif status == SHAPE:
                errors += 1
                body = f"<error message={quoteattr('shapes differ')}>{detail}</error>"
            elif status not in (PASS, WARN, "idle"):
                body += f"<skipped message={quoteattr(status)}/>"
            cases.append(f"  <testcase classname={quoteattr('nauscat.diff')} name={quoteattr(name)}>{body}</testcase>")
    head = (f'<testsuite name="nauscat-diff" tests="{len(cases)}" failures="{failures}" errors="{errors}">')
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + head + "\n" + "\n".join(cases) + "\n</testsuite>\n"
