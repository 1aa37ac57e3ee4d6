// The designer view of a run in progress: recolours each node and refreshes the
// blackboard from the run's server-sent events (the snapshots the live page gets).
(function () {
  const root = document.getElementById('designer');
  const run = root.dataset.run;
  const $ = (id) => document.getElementById(id);
  const words = { R: 'running', S: 'succeeded', F: 'failed', s: 'succeeded earlier', f: 'failed earlier', h: 'halted', i: 'not run' };
  function show(s) {
    $('state').textContent = s.state;
    $('t').textContent = s.t_s.toFixed(1);
    for (let i = 0; i < s.nodes.length; i++) {
      const g = $('node-' + i);
      const c = s.nodes[i];
      if (g && g.dataset.status !== c) {
        g.dataset.status = c;
        g.setAttribute('class', 'node st-' + c);
        g.querySelector('title').textContent = words[c] || c;
      }
    }
    const table = $('board');
    const rows = Object.keys(s.board).sort().map(function (k) {
      const v = s.board[k];
      const esc = (t) => String(t).replace(/&/g, '&amp;').replace(/</g, '&lt;');
      return '<tr data-key="' + esc(k) + '"><td>' + esc(k) + '</td><td class="value">' + esc(v[0]) + '</td><td class="at">' + v[1].toFixed(2) + '</td></tr>';
    });
    table.innerHTML = '<tr><th>Key</th><th>Value</th><th>Written at (s)</th></tr>' + rows.join('');
    if (s.state === 'finished') {
      $('finished').hidden = false;
    }
  }
  const es = new EventSource('/api/runs/' + run + '/events');
  es.onmessage = function (e) {
    const s = JSON.parse(e.data);
    show(s);
    if (s.state === 'finished') {
      es.close();
    }
  };
})();
