// The live page: follows the run's server-sent events; every browser gets the same
// snapshots. Confirm and Stop post forms with the session's CSRF token.
(function () {
  const root = document.getElementById('live');
  const run = root.dataset.run;
  const csrf = document.querySelector('meta[name=csrf]').content;
  const $ = (id) => document.getElementById(id);
  let ticket = null;
  function post(path, fields) {
    const body = new URLSearchParams(Object.assign({ csrf: csrf }, fields));
    return fetch(path, { method: 'POST', body: body, credentials: 'same-origin' });
  }
  function plot(svg, points, limit) {
    const w = 400, h = 120;
    const tmax = Math.max(10, points.length ? points[points.length - 1][0] : 0);
    const tmin = points.length ? points[0][0] : 0;
    const vmax = Math.max(limit * 1.2, ...points.map((p) => p[1]), 1);
    const x = (t) => ((t - tmin) / Math.max(tmax - tmin, 1e-9)) * w;
    const y = (v) => h - (v / vmax) * h;
    const line = points.map((p) => x(p[0]).toFixed(1) + ',' + y(p[1]).toFixed(1)).join(' ');
    svg.innerHTML =
      '<line x1="0" x2="' + w + '" y1="' + y(limit) + '" y2="' + y(limit) + '" class="limit"/>' +
      '<text x="4" y="' + (y(limit) - 3) + '" class="limit-label">limit ' + limit.toFixed(0) + ' N</text>' +
      '<polyline points="' + line + '" class="trace"/>';
  }
  function show(s) {
    $('state').textContent = s.state;
    $('t').textContent = s.t_s.toFixed(1);
    $('seq').textContent = s.seq;
    $('activity').textContent = s.activity;
    $('steps').innerHTML = s.steps.map((st) => '<li class="' + st.status + '">' + st.name + ' <small>' + st.status + '</small></li>').join('');
    $('log').innerHTML = s.log.map((l) => '<li>' + l.replace(/</g, '&lt;') + '</li>').join('');
    plot($('force-plot'), s.force, s.force_limit_n);
    plot($('skin-plot'), s.skin, s.skin_limit_n);
    if (s.question) {
      ticket = s.question.ticket;
      $('question-text').textContent = s.question.message;
      $('question').hidden = false;
    } else {
      ticket = null;
      $('question').hidden = true;
    }
    if (s.state === 'finished') {
      $('stop').disabled = true;
      $('outcome').hidden = false;
      $('outcome').textContent = s.outcome || '';
      $('report-link').hidden = false;
      events.close();
    }
  }
  const events = new EventSource('/api/runs/' + run + '/events');
  events.onmessage = (e) => show(JSON.parse(e.data));
  $('approve').onclick = () => ticket !== null && post('/runs/' + run + '/confirm', { ticket: ticket, answer: 'approve' });
  $('refuse').onclick = () => ticket !== null && post('/runs/' + run + '/confirm', { ticket: ticket, answer: 'refuse' });
  $('stop').onclick = () => post('/runs/' + run + '/stop', {});
})();
