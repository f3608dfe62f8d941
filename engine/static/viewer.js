// manip viewer: asks this service (/v1/) and shows its answers. No external resources.
"use strict";

const $ = (selector) => document.querySelector(selector);

function element(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === "text") node.textContent = value; else node.setAttribute(key, value);
  }
  for (const child of children) node.append(child);
  return node;
}

async function ask(path, body) {
  const response = await fetch("/v1" + path, body === undefined ? {} :
    {method: "POST", headers: {"Content-Type": "application/json"}, body: JSON.stringify(body)});
  const answer = await response.json();
  if (!response.ok) throw new Error(answer.error || response.statusText);
  return answer;
}

function fill(id, names, chosen) {
  const select = $("#" + id);
  for (const name of names) select.append(element("option", {value: name, text: name.replaceAll("_", " ")}));
  if (chosen && names.includes(chosen)) select.value = chosen;
}

async function start() {
  const choices = await ask("/choices");
  fill("manipulator", choices.manipulators, "nexi");
  fill("object", choices.objects, "box_with_handles");
  fill("orientation", choices.orientations, "flat");
  fill("support", choices.supports, "table");
  fill("receiver", choices.receivers, "human");
  $("#scene").addEventListener("submit", (event) => { event.preventDefault(); show(); });
}

function scene() {
  const chosen = {};
  for (const id of ["manipulator", "object", "orientation", "support", "receiver"]) chosen[id] = $("#" + id).value;
  return chosen;
}

async function show() {
  const results = $("#results");
  results.replaceChildren(element("p", {class: "hint", text: "Reasoning…"}));
  try {
    const query = scene();
    const [strategies, explained] = await Promise.all([ask("/plan", {...query, top: 5}), ask("/explain", query)]);
    results.replaceChildren(...render(strategies, explained));
    if (strategies.length) results.insertBefore(await routeCard(query), results.children[1] || null);
  } catch (error) {
    results.replaceChildren(element("p", {class: "error", text: error.message}));
  }
}

function render(strategies, explained) {
  const parts = [];
  const summary = explained.summary;
  if (!strategies.length) {
    const steps = summary.impossible_steps.join(", ");
    const card = element("div", {class: "card impossible", id: "impossible"},
      element("h2", {text: `Impossible at step ${steps}`}),
      element("p", {text: "No value of the step survives; each was rejected:"}));
    const list = element("ul");
    for (const reason of summary.no_option) {
      list.append(element("li", {class: "reason"},
        element("span", {class: "label", text: reason.label}), ` ${reason.value}: ${reason.detail} `,
        element("span", {class: "location", text: reason.location})));
    }
    card.append(list);
    parts.push(card);
  }
  strategies.forEach((strategy) => parts.push(strategyCard(strategy)));
  parts.push(rejections(explained.rejected || []));
  return parts;
}

function strategyCard(strategy) {
  const table = element("table", {class: "steps"}, element("tr", {}, element("th", {text: "#"}), element("th", {text: "step"}),
                                                           element("th", {text: "term"})));
  for (const step of strategy.steps) {
    table.append(element("tr", {}, element("td", {class: "step", text: String(step.step)}),
                          element("td", {class: "value", text: step.value}), element("td", {}, element("code", {text: step.term}))));
  }
  const probability = strategy.probability === null || strategy.probability === undefined ? "-" : strategy.probability.toFixed(3);
  const check = element("button", {type: "button", class: "check", text: "Check in simulation"});
  const outcome = element("div", {class: "outcome"});
  check.addEventListener("click", () => simulate(strategy.rank, check, outcome));
  return element("div", {class: "card strategy", "data-rank": String(strategy.rank)},
    element("h3", {}, `Rank ${strategy.rank} `, element("span", {class: "probability", text: `P = ${probability}`})),
    element("p", {class: "why", text: strategy.reason || ""}), table, check, outcome);
}

// The simulation check of one strategy, as a job of the service: started, then polled until done.
async function simulate(rank, button, outcome) {
  button.disabled = true;
  outcome.replaceChildren(element("p", {class: "hint", text: "Simulating in PyBullet…"}));
  try {
    let job = await ask("/simcheck", {...scene(), strategy: rank});
    while (job.state === "queued" || job.state === "running") {
      await new Promise((resolve) => setTimeout(resolve, 1000));
      job = await ask("/jobs/" + job.id);
    }
    if (job.state === "failed") throw new Error(job.error);
    const physics = job.result.physics;
    const verdict = element("p", {class: job.result.agrees ? "agrees" : "disagrees",
      text: `Physics: ${physics.verdict} (${physics.detail}); ${job.result.agrees ? "agrees" : "disagrees"} with the reasoner`});
    const steps = element("ol", {class: "physics-steps"});
    for (const step of physics.steps) steps.append(element("li", {text: `${step.ok ? "ok" : "failed"}: ${step.detail}`}));
    const pictures = element("div", {class: "snapshots"});
    for (const url of job.snapshots) {
      const name = url.split("/").pop().replace(".png", "").replaceAll("-", " ");
      pictures.append(element("figure", {}, element("img", {src: url, alt: name, loading: "lazy"}),
                              element("figcaption", {text: name})));
    }
    outcome.replaceChildren(verdict, steps, pictures);
  } catch (error) {
    outcome.replaceChildren(element("p", {class: "error", text: error.message}));
  } finally {
    button.disabled = false;
  }
}

// Nexi's route (manip navigate): the room from above, the receivers as the planner inflates them,
// the leg to the object and the leg to the receiver.
async function routeCard(query) {
  const card = element("div", {class: "card", id: "route"}, element("h2", {text: "Nexi's route (A*, section 4.7)"}));
  try {
    const route = await ask("/navigate", query);
    card.append(routeDrawing(route));
    const lengths = route.legs.map((leg) => `to the ${leg.kind} (${leg.target}), approached ${leg.approach}: ${leg.length.toFixed(0)} in`);
    card.append(element("p", {class: "why", text: lengths.join("; ")}));
  } catch (error) {
    card.append(element("p", {class: "error", text: error.message}));
  }
  return card;
}

function routeDrawing(route) {
  const svg = (tag, attributes) => {
    const node = document.createElementNS("http://www.w3.org/2000/svg", tag);
    for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
    return node;
  };
  const points = [route.scene.start, ...route.legs.flatMap((leg) => leg.waypoints)];
  for (const obstacle of route.obstacles) for (const corner of obstacle.core)
    points.push([corner[0] - obstacle.radius, corner[1] - obstacle.radius], [corner[0] + obstacle.radius, corner[1] + obstacle.radius]);
  const xs = points.map((p) => p[0]), ys = points.map((p) => p[1]);
  const [left, right, bottom, top] = [Math.min(...xs) - 10, Math.max(...xs) + 10, Math.min(...ys) - 10, Math.max(...ys) + 10];
  const drawing = svg("svg", {viewBox: `${left} ${-top} ${right - left} ${top - bottom}`, width: "100%", height: "260",
                              role: "img", "aria-label": "route from above"});
  const flip = (p) => `${p[0]},${-p[1]}`;   // y up, as the room's frame has it
  for (const obstacle of route.obstacles) {
    for (const corner of obstacle.core)
      drawing.append(svg("circle", {cx: corner[0], cy: -corner[1], r: obstacle.radius, class: "inflated"}));
    drawing.append(obstacle.core.length > 1 ? svg("polygon", {points: obstacle.core.map(flip).join(" "), class: "obstacle"})
                                            : svg("circle", {cx: obstacle.core[0][0], cy: -obstacle.core[0][1], r: 3, class: "obstacle"}));
    const label = svg("text", {x: obstacle.core[0][0], y: -obstacle.core[0][1] - obstacle.radius - 2, class: "name"});
    label.textContent = obstacle.name;
    drawing.append(label);
  }
  route.legs.forEach((leg, index) => {
    drawing.append(svg("polyline", {points: leg.waypoints.map(flip).join(" "), class: "leg leg-" + index}));
    drawing.append(svg("circle", {cx: leg.goal[0], cy: -leg.goal[1], r: 2.5, class: "goal leg-" + index}));
  });
  drawing.append(svg("circle", {cx: route.scene.start[0], cy: -route.scene.start[1], r: 3.5, class: "start"}));
  return drawing;
}

function rejections(rejected) {
  const card = element("div", {class: "card", id: "rejected"}, element("h2", {text: `Rejected values (${rejected.length})`}));
  for (const rejection of rejected) {
    const details = element("details", {class: "rejection"},
      element("summary", {}, `step ${rejection.step}: ${rejection.value} — `, element("span", {class: "label", text: rejection.label}),
              ` (${rejection.detail_words || ""}) `, element("span", {class: "location", text: rejection.location})));
    details.addEventListener("toggle", () => {
      if (details.open && !details.querySelector(".tree")) details.append(tree(rejection.explanation.tree));
    });
    card.append(details);
  }
  return card;
}

function tree(node) {
  const item = element("li", {class: "node"},
    element("span", {class: "kind " + node.kind, text: node.kind}), element("code", {class: "atom", text: node.atom}));
  if (node.label) item.append(" ", element("span", {class: "label", text: node.label}));
  if (node.location) item.append(" ", element("span", {class: "location", text: node.location}));
  for (const condition of node.conditions || []) item.append(element("div", {class: "why-not", text: "condition: " + condition}));
  for (const missing of node.why_not || []) item.append(element("div", {class: "why-not", text: "does not hold: " + missing.atom}));
  const children = element("ul", {class: "tree"});
  for (const child of node.children || []) children.append(tree(child));
  item.append(children);
  return element("ul", {class: "tree"}, item);
}

start().catch((error) => $("#results").replaceChildren(element("p", {class: "error", text: error.message})));
