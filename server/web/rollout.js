// Draws a controller's closed-loop rollouts (a RolloutResponse, see
// docs/model.md §10) as SVG: the walls, each vehicle's path with its
// heading every few steps, and a red ring where a scene first collides.
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";
const SCENE_COLOURS = ["#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
                       "#8c564b", "#e377c2", "#bcbd22"];

function svgEl(tag, attributes) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [name, value] of Object.entries(attributes || {})) {
    node.setAttribute(name, value);
  }
  return node;
}

// The part of the polygon `points` where normal . q <= offset (one
// Sutherland-Hodgman step): the wall's material inside the view.
function clipToWall(points, normal, offset) {
  const side = (p) => normal.x * p.x + normal.y * p.y - offset;
  const out = [];
  points.forEach((p, i) => {
    const q = points[(i + 1) % points.length];
    const sp = side(p), sq = side(q);
    if (sp <= 0) out.push(p);
    if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) {
      const t = sp / (sp - sq);
      out.push({ x: p.x + t * (q.x - p.x), y: p.y + t * (q.y - p.y) });
    }
  });
  return out;
}

// Grows `box` so that an axis-aligned wall whose face is near it shows a
// strip of its material (walls far away stay out of the picture).
function showWall(box, wall) {
  const nx = num(wall.normal.x), ny = num(wall.normal.y);
  const b = num(wall.offset), strip = 1, near = 5;
  if (ny === 1 && b > box.y0 - near) box.y0 = Math.min(box.y0, b - strip);
  if (ny === -1 && -b < box.y1 + near) box.y1 = Math.max(box.y1, -b + strip);
  if (nx === 1 && b > box.x0 - near) box.x0 = Math.min(box.x0, b - strip);
  if (nx === -1 && -b < box.x1 + near) box.x1 = Math.max(box.x1, -b + strip);
}

function rolloutSvg(response, headingEvery) {
  const trajectories = response.trajectories || [];
  const poses = trajectories.flatMap((t) => t.vehicles.flatMap((v) => v.poses));
  const xs = poses.map((p) => num(p.x)), ys = poses.map((p) => num(p.y));
  const margin = 1.5;
  const box = { x0: Math.min(...xs) - margin, x1: Math.max(...xs) + margin,
                y0: Math.min(...ys) - margin, y1: Math.max(...ys) + margin };
  const walls = (response.environment || {}).walls || [];
  for (const wall of walls) showWall(box, wall);
  // At least a third as high as wide, so that the paths stay readable.
  const lift = Math.max(0, (box.x1 - box.x0) / 3 - (box.y1 - box.y0));
  box.y1 += lift;
  const width = box.x1 - box.x0, height = box.y1 - box.y0;
  const svg = svgEl("svg", {
    viewBox: [box.x0, -box.y1, width, height].join(" "),
    width: 900, height: Math.max(120, Math.round(900 * height / width)),
  });
  // World y points up; SVG's down.
  const world = svgEl("g", { transform: "scale(1,-1)" });
  svg.append(world);
  const view = [{ x: box.x0, y: box.y0 }, { x: box.x1, y: box.y0 },
                { x: box.x1, y: box.y1 }, { x: box.x0, y: box.y1 }];
  for (const wall of walls) {
    const shape = clipToWall(view, { x: num(wall.normal.x),
                                     y: num(wall.normal.y) }, num(wall.offset));
    if (shape.length < 3) continue;
    world.append(svgEl("polygon", {
      class: "wall", fill: "#bbb",
      points: shape.map((p) => p.x + "," + p.y).join(" "),
    }));
  }
  const stroke = 0.004 * Math.max(width, height);
  trajectories.forEach((t, scene) => {
    const colour = SCENE_COLOURS[scene % SCENE_COLOURS.length];
    for (const vehicle of t.vehicles) {
      const path = vehicle.poses;
      world.append(svgEl("polyline", {
        class: "path", fill: "none", stroke: colour, "stroke-width": stroke,
        points: path.map((p) => num(p.x) + "," + num(p.y)).join(" "),
      }));
      path.forEach((p, step) => {
        if (step % headingEvery !== 0) return;
        const x = num(p.x), y = num(p.y), theta = num(p.theta);
        world.append(svgEl("line", {
          class: "heading", stroke: colour, "stroke-width": 2 * stroke,
          x1: x, y1: y, x2: x + 0.6 * Math.cos(theta),
          y2: y + 0.6 * Math.sin(theta),
        }));
      });
    }
    if (t.collided) {
      const step = Math.max(0, Math.min(num(t.first_collision_step),
                                        t.vehicles[0].poses.length - 1));
      for (const vehicle of t.vehicles) {
        const p = vehicle.poses[step];
        world.append(svgEl("circle", {
          class: "collision", fill: "none", stroke: "#d62728",
          "stroke-width": 2 * stroke, cx: num(p.x), cy: num(p.y), r: 0.5,
        }));
      }
    }
  });
  return svg;
}
