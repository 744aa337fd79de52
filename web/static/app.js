// fsidoe's dashboard: the campaigns in the store, one campaign's live progress, its design in the scaled
// plane and each point's time histories. State comes from the REST API; changes arrive as server-sent
// events (/api/events), so nothing polls.
'use strict';

const STATE_COLOURS = {
  pending: '#9e9e9e',
  running: '#1565c0',
  done: '#2e7d32',
  failed: '#c62828',
  timeout: '#ef6c00',
  cancelled: '#5d4037',
};
const ROLE_SYMBOLS = {
  train: 'circle',
  test: 'diamond',
  infill: 'square'
};

const view = {
  campaign: null,
  spec: null,
  points: null,
  done: null,
  point: null,
  refreshTimer: null
};

async function getJson(path) {
  const response = await fetch(path);
  const body = await response.json();
  if (!response.ok) throw new Error(`${path}: ${body.error}`);
  return body;
}

function element(tag, text, className) {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (className) e.className = className;
  return e;
}

function number(value, digits = 4) {
  return typeof value === 'number' ? Number(value.toPrecision(digits)).toString() : '';
}

function duration(seconds) {
  if (typeof seconds !== 'number') return 'unknown';
  if (seconds < 60) return `${Math.round(seconds)} s`;
  if (seconds < 3600) return `${Math.round(seconds / 60)} min`;
  return `${(seconds / 3600).toFixed(1)} h`;
}

async function loadCampaigns() {
  const {campaigns} = await getJson('/api/campaigns');
  const list = document.getElementById('campaigns');
  list.replaceChildren();
  for (const c of campaigns) {
    const item = element('li', c.name);
    item.dataset.name = c.name;
    item.append(element('small', `${c.counts.done}/${c.counts.total} done · ${c.state}`));
    if (c.name === view.campaign) item.classList.add('selected');
    item.addEventListener('click', () => {
      location.hash = encodeURIComponent(c.name);
    });
    list.append(item);
  }
  return campaigns;
}

async function selectCampaign(name) {
  view.campaign = name;
  view.point = null;
  document.getElementById('point').hidden = true;
  const campaign = await getJson(`/api/campaigns/${encodeURIComponent(name)}`);
  if (name !== view.campaign) return;
  view.spec = campaign.spec;
  document.getElementById('campaign').hidden = false;
  document.getElementById('campaign-name').textContent = name;
  const select = document.getElementById('objective');
  select.replaceChildren(...campaign.spec.objectives.map((o) => element('option', o)));
  showProgress(campaign);
  await loadPoints();
  await loadCampaigns();
  refreshAnalysis();
}

function showProgress(campaign) {
  const c = campaign.counts;
  const finished = c.done + c.failed + c.timeout + c.cancelled;
  const bar = document.getElementById('progress-bar');
  bar.style.width = `${c.total ? (100 * finished) / c.total : 0}%`;
  const text = document.getElementById('progress-text');
  text.textContent = `${c.done} of ${c.total} points done` +
      (c.pending + c.running > 0 ? ` · ETA ${duration(campaign.eta_s)}` : ' · complete');
  text.dataset.done = c.done;
  view.done = c.done;
  text.dataset.total = c.total;
  text.dataset.finished = finished;
  document.getElementById('counts').textContent =
      ['pending', 'running', 'done', 'failed', 'timeout', 'cancelled'].map((s) => `${s} ${c[s]}`).join(' · ');
}

async function loadPoints() {
  const name = view.campaign;
  const {points} = await getJson(`/api/campaigns/${encodeURIComponent(name)}/points`);
  if (name !== view.campaign) return;
  view.points = points;
  showTable(points);
  showDesign(points);
}

function showTable(points) {
  const objectives = view.spec.objectives;
  const head = document.querySelector('#points thead');
  const row = element('tr');
  for (const title
           of ['point', 'role', 'state', 'attempts', 'wall s', 'step', ...objectives, 'γ_FSI', 'γ_thrust'])
    row.append(element('th', title));
  head.replaceChildren(row);
  const body = document.querySelector('#points tbody');
  body.replaceChildren();
  for (const p of points) {
    const tr = element('tr');
    tr.dataset.point = p.id;
    tr.dataset.state = p.state;
    if (p.id === view.point) tr.classList.add('selected');
    const step = p.progress && p.progress.step !== undefined ? `${p.progress.step}/${p.progress.steps}` : '';
    const cells = [
      p.id, p.role, p.state, p.attempts, number(p.wall_s, 3), step,
      ...objectives.map((o) => number(p.objectives[o])), number(p.nondim.gamma_fsi, 3),
      number(p.nondim.gamma_thrust, 3)
    ];
    cells.forEach(
        (value, i) => tr.append(element('td', String(value), i === 2 ? `state-${p.state}` : undefined)));
    tr.addEventListener('click', () => selectPoint(p.id));
    body.append(tr);
  }
}

// The design in the scaled plane of the first two variables: log axes where the variable is log-scaled,
// one trace per role (its symbol), coloured by state.
function showDesign(points) {
  const variables = view.spec.variables;
  if (variables.length < 2) return;
  const [vx, vy] = variables;
  const traces = Object.keys(ROLE_SYMBOLS)
                     .map((role) => {
                       const mine = points.filter((p) => p.role === role);
                       return {
                         name: role,
                         type: 'scatter',
                         mode: 'markers',
                         x: mine.map((p) => p.physical[vx.name]),
                         y: mine.map((p) => p.physical[vy.name]),
                         text: mine.map((p) => `${p.id} (${p.state})`),
                         marker: {
                           symbol: ROLE_SYMBOLS[role],
                           size: 11,
                           color: mine.map((p) => STATE_COLOURS[p.state]),
                           line: {width: 1, color: '#333'}
                         },
                       };
                     })
                     .filter((t) => t.x.length > 0);
  const axis = (v) => ({title: {text: v.name}, type: v.scale === 'log' ? 'log' : 'linear'});
  Plotly.react(
      'design-plot', traces, {
        title: {text: 'design (colour: state)'},
        xaxis: axis(vx),
        yaxis: axis(vy),
        margin: {t: 40, r: 10},
        legend: {orientation: 'h'},
      },
      {displaylogo: false, responsive: true});
}

async function selectPoint(id) {
  view.point = id;
  for (const tr of document.querySelectorAll('#points tbody tr'))
    tr.classList.toggle('selected', tr.dataset.point === id);
  const base = `/api/campaigns/${encodeURIComponent(view.campaign)}/points/${encodeURIComponent(id)}`;
  const point = await getJson(base);
  const section = document.getElementById('point');
  section.hidden = false;
  document.getElementById('point-name').textContent = `${id}: ${point.state}, ${point.role}`;
  const attempts = document.querySelector('#attempts tbody');
  attempts.replaceChildren();
  for (const a of point.attempts) {
    const tr = element('tr');
    for (const value
             of [a.number, a.outcome, a.exit_code ?? '', a.host,
                 new Date(a.started_at * 1000).toLocaleTimeString(), a.message])
      tr.append(element('td', String(value)));
    attempts.append(tr);
  }
  const last = point.attempts[point.attempts.length - 1];
  const stderr = document.getElementById('stderr');
  stderr.textContent = last ? last.stderr_tail : '';
  stderr.hidden = !stderr.textContent;
  if (!point.result || !point.result.history) {
    Plotly.purge('history-plot');
    return;
  }
  const history = await getJson(`${base}/history`);
  if (id !== view.point) return;
  const t = history.columns.t;
  // Stacked panels over one time axis: C_T, the tip's deflection, bending and twist, and the coupling's
  // sub-iterations per step; the columns the solver wrote, in this order.
  const names =
      ['C_T', 'tip_deflection', 'bending_deg', 'twist_deg', 'n_fsi'].filter((n) => history.columns[n]);
  const height = 1 / names.length;
  const panels = names.map(
      (name, i) => [name, i === 0 ? 'y' : `y${i + 1}`, [1 - (i + 1) * height + 0.03, 1 - i * height - 0.03]]);
  const layout = {
    title: {text: `${id}: C_T(t), deflection, bending, twist, sub-iterations per step`},
    xaxis: {title: {text: 't'}, anchor: panels.length ? panels[panels.length - 1][1] : 'y'},
    margin: {t: 40},
    showlegend: false,
  };
  panels.forEach(([name, axis, domain]) => {
    layout[axis === 'y' ? 'yaxis' : `yaxis${axis.slice(1)}`] = {title: {text: name}, domain, anchor: 'x'};
  });
  const series = panels.map(
      ([name, axis]) =>
          ({name, x: t, y: history.columns[name], yaxis: axis, type: 'scatter', mode: 'lines'}));
  Plotly.react('history-plot', series, layout, {displaylogo: false, responsive: true});
}

// Physical values evenly spaced in the variable's scaled coordinate (log10 where it is log-scaled).
function scaledRange(v, n) {
  const scale = (x) => (v.scale === 'log' ? Math.log10(x) : x);
  const lo = scale(v.min);
  const hi = scale(v.max);
  return Array.from({length: n}, (_, i) => {
    const s = lo + ((hi - lo) * i) / (n - 1);
    return v.scale === 'log' ? 10 ** s : s;
  });
}

function axisOf(v) {
  return {title: {text: v.name}, type: v.scale === 'log' ? 'log' : 'linear'};
}

// The objective's WAS surrogate as a contour map over the first two variables (any others at the centre
// of the box: a slice), with the done training and test points, and its members' PRESS and weights.
async function showSurrogate() {
  const name = view.campaign;
  const objective = document.getElementById('objective').value;
  const base = `/api/campaigns/${encodeURIComponent(name)}/surrogates`;
  // Only the objective shown: each one listed is fitted first when its training points changed.
  const {surrogates} = await getJson(`${base}?objective=${encodeURIComponent(objective)}`);
  if (name !== view.campaign || objective !== document.getElementById('objective').value) return;
  const entry = surrogates.find((s) => s.objective === objective);
  const members = document.querySelector('#surrogate-members tbody');
  members.replaceChildren();
  const status = document.getElementById('surrogate-status');
  if (!entry || entry.version === null) {
    status.textContent = entry ? entry.error : '';
    Plotly.purge('surrogate-plot');
    return;
  }
  for (const m of entry.members) {
    const tr = element('tr');
    for (const value of [m.name, number(m.press, 3), number(m.weight, 3)])
      tr.append(element('td', String(value)));
    members.append(tr);
  }
  const variables = view.spec.variables;
  status.textContent = `version ${entry.version} on ${entry.points} training points` +
      (variables.length > 2 ? '; the other variables at the centre of the box' : '');
  if (variables.length < 2) return;
  const [vx, vy] = variables;
  const n = 30;
  const xs = scaledRange(vx, n);
  const ys = scaledRange(vy, n);
  const centre = {};
  for (const v of variables.slice(2)) centre[v.name] = scaledRange(v, 3)[1];
  const grid = [];
  for (const y of ys)
    for (const x of xs) grid.push({...centre, [vx.name]: x, [vy.name]: y});
  const response = await fetch(`${base}/${encodeURIComponent(objective)}/predict`, {
    method: 'POST',
    headers: {'Content-Type': 'application/json'},
    body: JSON.stringify({points: grid}),
  });
  const prediction = await response.json();
  if (!response.ok) throw new Error(`predict: ${prediction.error}`);
  if (name !== view.campaign || objective !== document.getElementById('objective').value) return;
  const z = ys.map((_, j) => prediction.mean.slice(j * n, (j + 1) * n));
  const traces =
      [{type: 'contour', x: xs, y: ys, z, colorscale: 'Viridis', colorbar: {title: {text: objective}}}];
  for (const role of ['train', 'test']) {
    const mine = (view.points || []).filter((p) => p.role === role && p.state === 'done');
    traces.push({
      name: role,
      type: 'scatter',
      mode: 'markers',
      x: mine.map((p) => p.physical[vx.name]),
      y: mine.map((p) => p.physical[vy.name]),
      text: mine.map((p) => `${p.id}: ${number(p.objectives[objective])}`),
      marker: {
        symbol: ROLE_SYMBOLS[role],
        size: 10,
        color: role === 'train' ? '#fff' : '#f44336',
        line: {width: 1}
      },
    });
  }
  Plotly.react(
      'surrogate-plot', traces, {
        title: {text: `${objective}: WAS surrogate v${entry.version}`},
        xaxis: axisOf(vx),
        yaxis: axisOf(vy),
        margin: {t: 40},
        legend: {orientation: 'h', y: -0.2},
      },
      {displaylogo: false, responsive: true});
}

// One scaling law, log-log: the done points and the fitted power law over their range.
function plotLaw(div, law, key, xTitle, yTitle) {
  const x = law.points.map((p) => p[key]);
  const y = law.points.map((p) => p.y);
  const traces =
      [{name: 'points', type: 'scatter', mode: 'markers', x, y, text: law.points.map((p) => p.id)}];
  if (law.fit && x.length > 0) {
    const lo = Math.log10(Math.min(...x.filter((v) => v > 0)));
    const hi = Math.log10(Math.max(...x));
    const line = Array.from({length: 20}, (_, i) => 10 ** (lo + ((hi - lo) * i) / 19));
    traces.push({
      name: `${number(law.fit.coefficient, 3)}·x^${number(law.fit.exponent, 3)} (R² ${
          number(law.fit.r_squared, 3)})`,
      type: 'scatter',
      mode: 'lines',
      x: line,
      y: line.map((v) => law.fit.coefficient * v ** law.fit.exponent),
    });
  }
  Plotly.react(
      div, traces, {
        title: {text: law.law},
        xaxis: {title: {text: xTitle}, type: 'log'},
        yaxis: {title: {text: yTitle}, type: 'log'},
        margin: {t: 40},
        legend: {orientation: 'h', y: -0.25},
      },
      {displaylogo: false, responsive: true});
}

async function showScaling() {
  const name = view.campaign;
  const scaling = await getJson(`/api/campaigns/${encodeURIComponent(name)}/scaling`);
  if (name !== view.campaign) return;
  plotLaw('scaling-thrust', scaling.thrust, 'gamma_thrust', 'γ_thrust', '<C_T>/(Π1·St)');
  plotLaw('scaling-coupling', scaling.coupling, 'gamma_fsi', 'γ_FSI', '<N_FSI>');
}

// Surrogates are refitted as training points finish, which takes a while: one look at a time, and one
// more after it when points finished meanwhile.
const analysis = {
  running: false,
  again: false
};
async function refreshAnalysis() {
  if (analysis.running) {
    analysis.again = true;
    return;
  }
  analysis.running = true;
  try {
    await Promise.all([showSurrogate(), showScaling()]);
  } catch (error) {
    console.error(error);
  }
  analysis.running = false;
  if (analysis.again) {
    analysis.again = false;
    refreshAnalysis();
  }
}

document.getElementById('objective').addEventListener('change', () => showSurrogate().catch(console.error));

// Many events arrive in bursts (progress lines, state changes): one refresh per burst.
function scheduleRefresh() {
  if (view.refreshTimer) return;
  view.refreshTimer = setTimeout(async () => {
    view.refreshTimer = null;
    try {
      const campaign = await getJson(`/api/campaigns/${encodeURIComponent(view.campaign)}`);
      const moreDone = campaign.counts.done !== view.done;
      showProgress(campaign);
      if (moreDone) refreshAnalysis();
      await loadPoints();
      await loadCampaigns();
    } catch (error) {
      console.error(error);
    }
  }, 250);
}

// The campaign named in the URL's fragment, else the first one (named there without a hashchange).
async function showInitialCampaign() {
  const campaigns = await loadCampaigns();
  let name = decodeURIComponent(location.hash.slice(1));
  if (!name && campaigns.length > 0) {
    name = campaigns[0].name;
    history.replaceState(null, '', `#${encodeURIComponent(name)}`);
  }
  if (name) await selectCampaign(name);
}

// One look at a time: events arrive in bursts while no campaign is shown yet.
let initialLook = null;
function showInitialCampaignOnce() {
  if (!initialLook)
    initialLook = showInitialCampaign().finally(() => {
      initialLook = null;
    });
  return initialLook;
}

// Subscribes first and reads the snapshot once the stream is open: whatever changes after the snapshot
// arrives as an event, and an event the snapshot already shows only causes a refresh.
function subscribe() {
  const connection = document.getElementById('connection');
  // The browser reconnects by itself and resumes with Last-Event-ID when the server ends a stream.
  const events = new EventSource('/api/events');
  let opened = false;
  events.onopen = () => {
    connection.textContent = 'live';
    connection.dataset.state = 'live';
    if (!opened) showInitialCampaignOnce().catch(console.error);
    opened = true;
  };
  events.onerror = () => {
    connection.textContent = 'reconnecting';
    connection.dataset.state = 'connecting';
  };
  const onEvent = (message) => {
    const event = JSON.parse(message.data);
    if (view.campaign === null)
      showInitialCampaignOnce().catch(console.error);
    else if (event.campaign === view.campaign)
      scheduleRefresh();
    else
      loadCampaigns().catch(console.error);
    if (event.kind === 'point_state' && event.point === view.point && event.state === 'done')
      selectPoint(view.point).catch(console.error);
  };
  for (const kind of ['point_state', 'progress', 'campaign_state', 'campaign_created'])
    events.addEventListener(kind, onEvent);
}

window.addEventListener('hashchange', () => {
  const name = decodeURIComponent(location.hash.slice(1));
  if (name) selectCampaign(name).catch(console.error);
});

subscribe();
