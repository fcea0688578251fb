// The d3-shape peer of `cardinal svg`: node d3_svg.mjs IN.csv OUT.svg
// Reads an x,y CSV (one header row) at once, draws the closed uniform Catmull-Rom curve
// (alpha 0, d3's default 3 digits) with y negated as cardinal does, writes the SVG once.
import { readFileSync, writeFileSync } from "node:fs";
import { curveCatmullRomClosed, line } from "d3-shape";

const [input, output] = process.argv.slice(2);
const rows = readFileSync(input, "latin1").split("\n");
const points = [];
let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
for (let i = 1; i < rows.length; i++) {
  const row = rows[i], comma = row.indexOf(",");
  if (comma < 0) continue;
  const x = parseFloat(row.slice(0, comma)), y = -parseFloat(row.slice(comma + 1));
  points.push([x, y]);
  if (x < x0) x0 = x; if (x > x1) x1 = x; if (y < y0) y0 = y; if (y > y1) y1 = y;
}
const d = line().curve(curveCatmullRomClosed.alpha(0))(points);
const m = Math.max(x1 - x0, y1 - y0) / 100, box = [x0 - m, y0 - m, x1 - x0 + 2 * m, y1 - y0 + 2 * m];
writeFileSync(output, `<svg xmlns="http://www.w3.org/2000/svg" viewBox="${box.join(" ")}">` +
  `<path d="${d}" fill="none" stroke="black" stroke-width="${m / 5}"/></svg>\n`);
