// The d3-shape peer of `cardinal path` on a collection: node d3_geojson.mjs IN.geojson OUT.txt
// Parses the GeoJSON at once, draws each LineString feature as d3's uniform Catmull-Rom
// (alpha 0, 3 digits, y negated as cardinal does), one path a line, written once.
import { readFileSync, writeFileSync } from "node:fs";
import { curveCatmullRom, line } from "d3-shape";

const [input, output] = process.argv.slice(2);
const doc = JSON.parse(readFileSync(input, "utf8"));
const draw = line().x((p) => p[0]).y((p) => -p[1]).curve(curveCatmullRom.alpha(0)).digits(3);
const lines = [];
for (const feature of doc.features) lines.push(draw(feature.geometry.coordinates));
writeFileSync(output, lines.join("\n") + "\n");
