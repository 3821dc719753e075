#!/usr/bin/env bash
# Re-renders every scene picture of the docs, headless (the commands are the documentation). The ports
# and views are found, not listed: every project file of each scene folder under projects/, every
# pipeline it has (images/SCENE-PORT-VIEW.png; the demo: images/earth-demo.png).
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/images
nauscat render projects/demo/earth.xml -o $out/earth-demo.png --size 320x320
pipelines() {  # the pipelines of a project, by name
    "$(dirname "$(command -v nauscat)")/python" -c 'import sys, nauscat; print(*[p.name for p in nauscat.load(sys.argv[1]).pipelines])' "$1"
}
for folder in projects/*/; do
    scene=$(basename "$folder")
    [ "$scene" = demo ] && continue
    size=240x180  # the scenes' pictures: 200x200 from space (a globe), 240x180 otherwise
    [ "$scene" = earth-from-space ] && size=200x200
    for project in "$folder"*.xml; do
        port=$(basename "$project" .xml)
        for view in $(pipelines "$project"); do
            nauscat render "$project" --pipeline "$view" --size "$size" -o "$out/$scene-$port-$view.png"
        done
    done
done
