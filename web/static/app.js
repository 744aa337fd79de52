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
  showProgress(campaign);
  await loadPoints();
  await loadCampaigns();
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
  text.dataset.total = c.total;
  text.dataset.finished = finished;
  document.getElementById('counts').textContent =
      ['pending', 'running', 'done', 'failed', 'timeout', 'cancelled'].map((s) => `${s} ${c[s]}`).join(' · ');
}

async function loadPoints() {
  const name = view.campaign;
  const {points} = await getJson(`/api/campaigns/${encodeURIComponent(name)}/points`);
  if (name !== view.campaign) return;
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
  // Three stacked panels over one time axis: C_T, the tip's deflection, the coupling's sub-iterations.
  const panels = [
    ['C_T', 'y', [0.7, 1]], ['tip_deflection', 'y2', [0.37, 0.63]], ['n_fsi', 'y3', [0, 0.3]]
  ].filter(([name]) => history.columns[name]);
  const layout = {
    title: {text: `${id}: C_T(t), tip deflection, sub-iterations per step`},
    xaxis: {title: {text: 't'}, anchor: 'y3'},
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

// Many events arrive in bursts (progress lines, state changes): one refresh per burst.
function scheduleRefresh() {
  if (view.refreshTimer) return;
  view.refreshTimer = setTimeout(async () => {
    view.refreshTimer = null;
    try {
      showProgress(await getJson(`/api/campaigns/${encodeURIComponent(view.campaign)}`));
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
