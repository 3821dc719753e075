#!/usr/bin/env python
"""How many more of Nau3D's corpus projects render with `--glsl-compat`: every in-scope project the
corpus table (bench/results/corpus.json) has refused is tried again as bench/corpus.py tries it (without
--lenient, with it, then with a stand-in for a file missing upstream), the rewrites on; each rewrite's
located warning is kept. Projects that already render cannot change: a rewrite applies only to what a
strict compiler or linker refuses.

    python bench/glsl_compat.py      # writes bench/results/glsl-compat.json and .md
"""
from __future__ import annotations

import json
import os
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import corpus  # noqa: E402


def main() -> int:
    table = json.loads((corpus.ROOT / "bench" / "results" / "corpus.json").read_text())
    refused = [r["project"] for r in table["rows"] if r["outcome"] == "refused" and not r["out_of_scope"]]
    os.environ["NAUSCAT_GLSL_COMPAT"] = "1"
    rows = []
    for rel in refused:
        row = corpus.classify(corpus.CORPUS / rel)
        row["before"] = "refused"
        # a stand-in's temporary copy of the corpus, named as such
        row["rewrites"] = [re.sub(r"/tmp/tmp\w+/", "<copy>/", w) for w in row.get("warnings", []) if "--glsl-compat" in w]
        rows.append(row)
        print(f"[glsl-compat] {row['outcome']:<24} {rel}", file=sys.stderr)
    now = [r for r in rows if r["outcome"].startswith("renders")]
    out = corpus.ROOT / "bench" / "results"
    (out / "glsl-compat.json").write_text(json.dumps({"refused_before": len(rows), "render_now": len(now),
                                                      "rows": rows}, indent=2) + "\n")
    lines = [f"`python bench/glsl_compat.py`: of the {len(rows)} in-scope corpus projects refused without "
             f"`--glsl-compat` (bench/results/corpus.json), **{len(now)} render with it**.", "",
             "| project | outcome with --glsl-compat | rewrites (located warnings) / why still refused |", "|---|---|---|"]
    for r in rows:
        detail = "; ".join(corpus.short(w)[:220] for w in r["rewrites"]) or corpus.why(r)
        lines.append(f"| {r['project']} | {r['outcome']} | {detail} |")
    (out / "glsl-compat.md").write_text("\n".join(lines) + "\n")
    print(json.dumps({"refused_before": len(rows), "render_now": len(now)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
